// The per-pixel loops of the camera profile (camera_profile.h), one image row at a time: the
// image motion over the exposure, the views averaged along it, vignetting and the sensor's
// exposure with noise. Each has a scalar form and an AVX2 form (camera_rows_avx2.cc) that
// gives the same bits: the same IEEE operations in the same order, no fused multiply-add.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define THICKET_CAMERA_ROWS_AVX2 1
#else
#define THICKET_CAMERA_ROWS_AVX2 0
#endif

namespace thicket::render::detail {

// Where a pixel's point at the start of the exposure is at its end: rotation R (row-major),
// camera translation c, intrinsics.
struct MotionRow {
  float R[9];
  float c[3];
  float fx, fy, cx, cy;
};

// du, dv of pixels [0, cols) of the row at normalised y, depth z (+inf: a point at infinity,
// which moves with the rotation only).
inline void image_motion_row_scalar(const MotionRow& m, const float* z, int cols, float y,
                                    float* du, float* dv, int u0 = 0) {
  const float* R = m.R;
  for (int u = u0; u < cols; ++u) {
    const float x = (static_cast<float>(u) + 0.5f - m.cx) / m.fx;
    const bool finite = std::isfinite(z[u]);
    const float s = finite ? z[u] : 1.0f, t = finite ? 1.0f : 0.0f;
    const float px = R[0] * x * s + R[1] * y * s + R[2] * s + t * m.c[0];
    const float py = R[3] * x * s + R[4] * y * s + R[5] * s + t * m.c[1];
    const float pz = std::max(R[6] * x * s + R[7] * y * s + R[8] * s + t * m.c[2], 1e-6f);
    du[u] = m.fx * (px / pz - x);
    dv[u] = m.fy * (py / pz - y);
  }
}

// An 8-bit BGR image whose buffer has at least 8 readable bytes after its last pixel.
struct BlurImage {
  const std::uint8_t* data;
  std::size_t step;  // bytes per row
  int width, height;
};

// cv::remap's bilinear weights (OpenCV 4.6, INTER_LINEAR, 8 bits) by the map's fraction
// index (y / 32) * 32 + (x / 32), as pairs of int16: [2 i] = w00 | w01 << 16,
// [2 i + 1] = w10 | w11 << 16. They sum to 32768, but index 0 has w00 = 32767 (OpenCV's table
// also has 31745 for 31744 at index 1; neither changes an 8-bit result).
const std::int32_t* remap_weight_pairs();

// Pixels [u0, u1) (u1 < 0: the width) of row v of the average of `samples` views of img: view j
// samples img, bilinearly as cv::remap with INTER_LINEAR and BORDER_REPLICATE, at (u + f du, v + f
// dv), f = (j + 0.5) / samples; out gets the BGR floats of the average (the views' 8-bit values
// summed, times 1 / samples), as remap, cv::accumulate and the scaling did.
inline void blur_row_scalar(const BlurImage& img, const float* du, const float* dv, int v,
                            int samples, float* out, int u0 = 0, int u1 = -1) {
  const std::int32_t* w = remap_weight_pairs();
  const auto scale = static_cast<float>(1.0 / samples);
  auto clamp = [](int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); };
  for (int u = u0; u < (u1 < 0 ? img.width : u1); ++u) {
    int sum[3] = {0, 0, 0};
    for (int j = 0; j < samples; ++j) {
      const float f = (static_cast<float>(j) + 0.5f) / static_cast<float>(samples);
      const float mx = static_cast<float>(u) + f * du[u];
      const float my = static_cast<float>(v) + f * dv[u];
      const int X = cvRound(mx * 32.0f), Y = cvRound(my * 32.0f);
      const int ix = X >> 5, iy = Y >> 5, frac = (Y & 31) * 32 + (X & 31);
      const int x0 = 3 * clamp(ix, img.width), x1 = 3 * clamp(ix + 1, img.width);
      const std::uint8_t* r0 =
          img.data + img.step * static_cast<std::size_t>(clamp(iy, img.height));
      const std::uint8_t* r1 =
          img.data + img.step * static_cast<std::size_t>(clamp(iy + 1, img.height));
      const std::int32_t top = w[2 * frac], bottom = w[2 * frac + 1];
      const int w00 = static_cast<std::int16_t>(top & 0xffff), w01 = top >> 16;
      const int w10 = static_cast<std::int16_t>(bottom & 0xffff), w11 = bottom >> 16;
      for (int c = 0; c < 3; ++c) {
        sum[c] += (r0[x0 + c] * w00 + r0[x1 + c] * w01 + r1[x0 + c] * w10 + r1[x1 + c] * w11 +
                   (1 << 14)) >>
                  15;
      }
    }
    for (int c = 0; c < 3; ++c) out[3 * u + c] = static_cast<float>(sum[c]) * scale;
  }
}

// Multiplies the BGR floats of pixels [u0, cols) by 1 - scale * (1 - c^2 c^2), where
// c^2 = 1 / (one_plus_x2[u] + y2) (one_plus_x2[u] = 1 + x^2 of column u, y2 = y^2 of the row).
inline void vignette_row_scalar(const double* one_plus_x2, double y2, double scale, int cols,
                                float* p, int u0 = 0) {
  for (int u = u0; u < cols; ++u) {
    const double c2 = 1.0 / (one_plus_x2[u] + y2);
    const auto f = static_cast<float>(1 - scale * (1 - c2 * c2));
    p[3 * u] *= f;
    p[3 * u + 1] *= f;
    p[3 * u + 2] *= f;
  }
}

// out[i] = the 8-bit value of s + n[i] sqrt(shot s + read2), s = gain light[i], i in [i0, n).
inline void expose_row_scalar(const float* light, const float* noise, int n, float gain, float shot,
                              float read2, std::uint8_t* out, int i0 = 0) {
  for (int i = i0; i < n; ++i) {
    const float s = gain * light[i];
    out[i] = cv::saturate_cast<std::uint8_t>(s + noise[i] * std::sqrt(shot * s + read2));
  }
}

#if THICKET_CAMERA_ROWS_AVX2
bool camera_rows_avx2();  // the CPU runs the AVX2 forms
void image_motion_row_avx2(const MotionRow& m, const float* z, int cols, float y, float* du,
                           float* dv);
void blur_row_avx2(const BlurImage& img, const float* du, const float* dv, int v, int samples,
                   float* out);
void vignette_row_avx2(const double* one_plus_x2, double y2, double scale, int cols, float* p);
void expose_row_avx2(const float* light, const float* noise, int n, float gain, float shot,
                     float read2, std::uint8_t* out);
#endif

}  // namespace thicket::render::detail
