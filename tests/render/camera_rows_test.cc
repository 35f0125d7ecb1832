// The camera profile's row loops: the AVX2 forms give the scalar forms' bits, on rows of
// every length around a vector's width, with sky (+inf), NaN and values that saturate; the
// views of the motion blur are cv::remap's and cv::accumulate's to the bit.
#include "../../src/render/camera_rows.h"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace thicket::render::detail {
namespace {

// The views as the camera profile took them before its own rows: a map per view, cv::remap
// (bilinear, replicated border), cv::accumulate, then the sum times 1 / samples.
cv::Mat blur_by_remap(const cv::Mat& bgr, const cv::Mat& du, const cv::Mat& dv, int samples) {
  cv::Mat sum(bgr.size(), CV_32FC3, cv::Scalar::all(0));
  cv::Mat map_x(bgr.size(), CV_32F), map_y(bgr.size(), CV_32F), view;
  for (int j = 0; j < samples; ++j) {
    const float f = (static_cast<float>(j) + 0.5f) / static_cast<float>(samples);
    for (int v = 0; v < bgr.rows; ++v) {
      for (int u = 0; u < bgr.cols; ++u) {
        map_x.at<float>(v, u) = static_cast<float>(u) + f * du.at<float>(v, u);
        map_y.at<float>(v, u) = static_cast<float>(v) + f * dv.at<float>(v, u);
      }
    }
    cv::remap(bgr, view, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::accumulate(view, sum);
  }
  sum *= 1.0 / samples;
  return sum;
}

enum class Form { kScalar, kAvx2 };

cv::Mat blur_by_rows(const cv::Mat& bgr, const cv::Mat& du, const cv::Mat& dv, int samples,
                     Form form) {
  std::vector<std::uint8_t> padded(bgr.total() * 3 + 8);
  std::memcpy(padded.data(), bgr.data, bgr.total() * 3);
  const BlurImage img{padded.data(), 3 * static_cast<std::size_t>(bgr.cols), bgr.cols, bgr.rows};
  cv::Mat out(bgr.size(), CV_32FC3);
  for (int v = 0; v < bgr.rows; ++v) {
#if THICKET_CAMERA_ROWS_AVX2
    if (form == Form::kAvx2) {
      blur_row_avx2(img, du.ptr<float>(v), dv.ptr<float>(v), v, samples, out.ptr<float>(v));
      continue;
    }
#endif
    blur_row_scalar(img, du.ptr<float>(v), dv.ptr<float>(v), v, samples, out.ptr<float>(v));
  }
  return out;
}

TEST(CameraRows, TheBlurredViewsAreCvRemapsToTheBit) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), kind(0, 9);
  std::uniform_real_distribution<float> motion(-7.0f, 7.0f);
  std::vector<Form> forms{Form::kScalar};
#if THICKET_CAMERA_ROWS_AVX2
  if (camera_rows_avx2()) forms.push_back(Form::kAvx2);
#endif
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const cv::Size size :
       {cv::Size(1, 1), cv::Size(9, 5), cv::Size(37, 23), cv::Size(320, 240)}) {
    cv::Mat bgr(size, CV_8UC3);
    for (int i = 0; i < 3 * size.area(); ++i) bgr.data[i] = static_cast<std::uint8_t>(byte(rng));
    cv::Mat du(size, CV_32F), dv(size, CV_32F);
    for (int i = 0; i < size.area(); ++i) {
      float* pu = du.ptr<float>() + i;
      float* pv = dv.ptr<float>() + i;
      switch (kind(rng)) {
        case 0:  // still: the views fall on the pixel grid
          *pu = *pv = 0;
          break;
        case 1:  // half-way between two 32nds of a pixel (rounded to even), for f = 1/2
          *pu = static_cast<float>(2 * (2 * byte(rng) - 255) + 1) / 32.0f;
          *pv = static_cast<float>(2 * (2 * byte(rng) - 255) + 1) / 32.0f;
          break;
        case 2:  // far outside, and undefined
          *pu = byte(rng) % 2 ? 3e9f : -3e9f;
          *pv = nan;
          break;
        default:
          *pu = motion(rng), *pv = motion(rng);
      }
    }
    for (int samples : {1, 3, 4}) {
      const cv::Mat want = blur_by_remap(bgr, du, dv, samples);
      for (Form form : forms) {
        const cv::Mat got = blur_by_rows(bgr, du, dv, samples, form);
        EXPECT_EQ(0, std::memcmp(want.data, got.data, want.total() * want.elemSize()))
            << size << ", " << samples << " samples, form " << static_cast<int>(form)
            << ": largest difference " << cv::norm(want, got, cv::NORM_INF);
      }
    }
  }
}

#if THICKET_CAMERA_ROWS_AVX2

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(CameraRows, TheAvx2FormsGiveTheScalarFormsBits) {
  if (!camera_rows_avx2()) GTEST_SKIP() << "this CPU has no AVX2";
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  MotionRow m{};
  for (float& r : m.R) r = unit(rng) - 0.5f;
  m.R[0] += 1, m.R[4] += 1, m.R[8] += 1;
  for (float& c : m.c) c = 0.05f * (unit(rng) - 0.5f);
  m.fx = m.fy = 208.5f, m.cx = 160.0f, m.cy = 120.0f;
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int cols : {1, 7, 8, 9, 16, 23, 320}) {
    std::vector<float> z(static_cast<std::size_t>(cols));
    for (int u = 0; u < cols; ++u) {
      const int kind = u % 11;
      z[static_cast<std::size_t>(u)] = kind == 3   ? inf
                                       : kind == 7 ? nan
                                       : kind == 9 ? 0.0f
                                                   : 30 * unit(rng);
    }
    std::vector<float> du0(z.size()), dv0(z.size()), du1(z.size()), dv1(z.size());
    for (float y : {-0.6f, 0.0f, 0.31f}) {
      image_motion_row_scalar(m, z.data(), cols, y, du0.data(), dv0.data());
      image_motion_row_avx2(m, z.data(), cols, y, du1.data(), dv1.data());
      EXPECT_TRUE(same_bits(du0, du1)) << cols << " columns";
      EXPECT_TRUE(same_bits(dv0, dv1)) << cols << " columns";
    }

    std::vector<double> one_plus_x2(z.size());
    for (int u = 0; u < cols; ++u) {
      const double x = (u + 0.5 - 160.0) / 208.5;
      one_plus_x2[static_cast<std::size_t>(u)] = 1.0 + x * x;
    }
    std::vector<float> p0(3 * z.size());
    for (float& p : p0) p = 255 * unit(rng);
    std::vector<float> p1 = p0;
    vignette_row_scalar(one_plus_x2.data(), 0.2, 0.37, cols, p0.data());
    vignette_row_avx2(one_plus_x2.data(), 0.2, 0.37, cols, p1.data());
    EXPECT_TRUE(same_bits(p0, p1)) << cols << " columns";

    const int n = 3 * cols;
    std::vector<float> light(static_cast<std::size_t>(n)), noise(light.size());
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (int i = 0; i < n; ++i) {
      const int kind = i % 13;
      light[static_cast<std::size_t>(i)] = kind == 2   ? 1e12f
                                           : kind == 5 ? inf
                                           : kind == 8 ? 0.0f
                                                       : 300 * unit(rng);
      noise[static_cast<std::size_t>(i)] = kind == 11 ? -1e6f : 4 * normal(rng);
    }
    std::vector<std::uint8_t> o0(light.size()), o1(light.size());
    expose_row_scalar(light.data(), noise.data(), n, 1.7f, 0.01f, 4.0f, o0.data());
    expose_row_avx2(light.data(), noise.data(), n, 1.7f, 0.01f, 4.0f, o1.data());
    EXPECT_EQ(o0, o1) << cols << " columns";
    // Half-way values round to even in both.
    const float halves[8] = {0.5f, 1.5f, 2.5f, 254.5f, 255.5f, -0.5f, -3.0f, 300.0f};
    const float zeros[8] = {};
    std::uint8_t h0[8], h1[8];
    expose_row_scalar(halves, zeros, 8, 1.0f, 0.0f, 0.0f, h0);
    expose_row_avx2(halves, zeros, 8, 1.0f, 0.0f, 0.0f, h1);
    EXPECT_EQ(0, std::memcmp(h0, h1, 8));
    EXPECT_EQ(h0[0], 0);
    EXPECT_EQ(h0[1], 2);
    EXPECT_EQ(h0[4], 255);
  }
}

#endif

}  // namespace
}  // namespace thicket::render::detail
