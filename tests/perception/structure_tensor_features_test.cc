#include "thicket/perception/structure_tensor_features.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

FeatureFrame tensor_frame_of_gray(const cv::Mat& gray) {
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return make_feature_frame(bgr, bgr);
}

// Stripes 4 px wide: across x (vertical stripes), across y, or across x + y (diagonal).
cv::Mat stripes(int w, int h, int dx, int dy) {
  cv::Mat g(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) g.at<uchar>(y, x) = ((dx * x + dy * y) / 4) % 2 ? 200 : 50;
  }
  return g;
}

// Shape, finiteness and determinism: feature_group_contract_test.cc.
TEST(StructureTensorFeatures, HistogramSplitsTheMeanCoherenceAndEigenvaluesAreOrdered) {
  const PatchGrid grid(320, 240);
  const StructureTensorFeatures st;
  cv::Mat g(240, 320, CV_8UC1);
  cv::RNG rng(11);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.2);
  cv::Mat a;
  st.compute(tensor_frame_of_gray(g), grid, a);
  ASSERT_EQ(a.cols, 3 * 11);
  for (int p = 0; p < a.rows; ++p) {
    for (int r = 0; r < kRegionCount; ++r) {
      const float* v = a.ptr<float>(p) + r * 11;
      float hist = 0;
      for (int j = 0; j < 8; ++j) hist += v[j];
      EXPECT_NEAR(hist, v[10], 1e-4);  // the histogram splits the mean coherence
      EXPECT_GE(v[8], v[9]);           // l1 >= l2
      EXPECT_GE(v[9], 0.0f);
      EXPECT_LE(v[10], 1.0f);
    }
  }
}

TEST(StructureTensorFeatures, ConstantImageHasNoStructure) {
  const PatchGrid grid(320, 240);
  const StructureTensorFeatures st;
  cv::Mat f;
  st.compute(tensor_frame_of_gray(cv::Mat(240, 320, CV_8UC1, cv::Scalar(77))), grid, f);
  EXPECT_TRUE(cv::checkRange(f));
  EXPECT_EQ(cv::norm(f, cv::NORM_INF), 0.0);
}

TEST(StructureTensorFeatures, StripesPutTheirWeightInTheBinOfTheirGradient) {
  const PatchGrid grid(320, 240);
  const StructureTensorFeatures st;
  // Vertical stripes: horizontal gradients, bin 0. Horizontal stripes: bin 4 (90 degrees).
  // Stripes across x + y: gradient along (1, 1), 45 degrees with y down, bin 2.
  const struct { int dx, dy, bin; } cases[] = {{1, 0, 0}, {0, 1, 4}, {1, 1, 2}};
  for (const auto& c : cases) {
    cv::Mat f;
    st.compute(tensor_frame_of_gray(stripes(320, 240, c.dx, c.dy)), grid, f);
    for (int p = 0; p < grid.patch_count(); ++p) {
      for (int r = 0; r < kRegionCount; ++r) {
        const float* v = f.ptr<float>(p) + r * 11;
        EXPECT_GT(v[c.bin], 0.5f) << "stripes " << c.dx << "," << c.dy << " patch " << p;
        EXPECT_NEAR(v[c.bin], v[10], 1e-5);  // all the coherence is in that bin
      }
    }
  }
}

TEST(StructureTensorFeatures, RampHasKnownEigenvalues) {
  // I = 2x: gx = 2 grey/px, gy = 0 away from the border, so l1 = 4, l2 = 0, coherence 1.
  const PatchGrid grid(128, 64, {16});
  cv::Mat g(64, 128, CV_8UC1);
  for (int x = 0; x < 128; ++x) g.col(x).setTo(2 * x);
  const StructureTensorFeatures st;
  cv::Mat f;
  st.compute(tensor_frame_of_gray(g), grid, f);
  for (int row = 0; row < grid.rows(); ++row) {
    for (int col = 1; col < grid.cols() - 1; ++col) {
      const float* v = f.ptr<float>(grid.index(row, col));
      EXPECT_NEAR(v[0], 1.0f, 1e-5);
      EXPECT_NEAR(v[8], 4.0f, 1e-4);
      EXPECT_NEAR(v[9], 0.0f, 1e-4);
      EXPECT_NEAR(v[10], 1.0f, 1e-5);
    }
  }
}

TEST(StructureTensorFeatures, ColumnsAreMeansOfTheirPatches) {
  const PatchGrid grid(96, 64, {16});
  cv::Mat g(64, 96, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  const StructureTensorFeatures st;
  cv::Mat f;
  st.compute(tensor_frame_of_gray(g), grid, f);
  for (int col = 0; col < grid.cols(); ++col) {
    for (int j = 0; j < 11; ++j) {
      double mean = 0;
      for (int row = 0; row < grid.rows(); ++row) mean += f.at<float>(grid.index(row, col), j);
      mean /= grid.rows();
      EXPECT_NEAR(f.at<float>(grid.index(0, col), 11 + j), mean, 1e-3 * (1 + std::abs(mean)));
    }
  }
}

// A frame of another size: feature_group_contract_test.cc.
TEST(StructureTensorFeatures, BadOptionsAreErrors) {
  StructureTensorOptions o;
  o.window_px = 4;
  EXPECT_THROW(StructureTensorFeatures{o}, core::InputError);
  o = {};
  o.orientation_bins = 1;
  EXPECT_THROW(StructureTensorFeatures{o}, core::InputError);
  o = {};
  o.min_trace = -1;
  EXPECT_THROW(StructureTensorFeatures{o}, core::InputError);
}

}  // namespace
}  // namespace thicket::perception
