#include "thicket/perception/flow_features.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

// A smooth random texture, so Farneback has structure everywhere.
cv::Mat texture(int w, int h, int seed) {
  cv::Mat noise(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  return noise;
}

TEST(FlowFeatures, ShiftedTextureGivesTheKnownFlow) {
  const cv::Mat big = texture(360, 280, 3);
  const cv::Mat prev = big(cv::Rect(20, 20, 320, 240)).clone();
  const cv::Mat next = big(cv::Rect(18, 21, 320, 240)).clone();  // scene moves +2 px x, -1 px y
  const PatchGrid grid(320, 240);
  const FlowFeatures group;
  cv::Mat out;
  group.compute(make_feature_frame(prev, next), grid, out);
  ASSERT_EQ(out.rows, grid.patch_count());
  ASSERT_EQ(out.cols, group.dims());
  const double true_mag = std::sqrt(5.0);
  // Away from the border, each patch sees the known flow.
  for (int row = 2; row < grid.rows() - 2; ++row) {
    for (int col = 2; col < grid.cols() - 2; ++col) {
      const float* f = out.ptr<float>(grid.index(row, col));
      EXPECT_NEAR(f[0], true_mag, 0.15) << row << "," << col;
      EXPECT_NEAR(f[3], 2.0, 0.15);
      EXPECT_NEAR(f[4], -1.0, 0.15);
      EXPECT_LE(f[1], f[0]);
      EXPECT_GE(f[2], f[0]);
      EXPECT_NEAR(f[5], 1.0, 0.1);  // uniform flow: every patch at the frame's median
    }
  }
}

TEST(FlowFeatures, StillFrameGivesNoFlow) {
  const cv::Mat img = texture(320, 240, 5);
  cv::Mat out;
  FlowFeatures().compute(make_feature_frame(img, img), PatchGrid(320, 240), out);
  // Farneback leaves a few hundredths of a pixel near the border; nothing like a motion.
  for (int p = 0; p < out.rows; ++p) {
    for (int r = 0; r < kRegionCount; ++r) {
      const float* f = out.ptr<float>(p) + 6 * r;
      EXPECT_LT(f[0], 0.05);
      EXPECT_LT(f[2], 0.25);
      EXPECT_NEAR(f[3], 0.0, 0.05);
      EXPECT_NEAR(f[4], 0.0, 0.05);
    }
  }
}

TEST(FlowFeatures, DisBackendAgreesOnAShift) {
  const cv::Mat big = texture(360, 280, 4);
  const cv::Mat prev = big(cv::Rect(20, 20, 320, 240)).clone();
  const cv::Mat next = big(cv::Rect(17, 20, 320, 240)).clone();
  FlowOptions o;
  o.method = FlowMethod::kDis;
  const PatchGrid grid(320, 240);
  cv::Mat out;
  FlowFeatures(o).compute(make_feature_frame(prev, next), grid, out);
  EXPECT_NEAR(out.at<float>(grid.index(7, 10), 3), 3.0, 0.2);
}

TEST(FlowBackend, UnknownMethodIsAnError) {
  const cv::Mat g(32, 32, CV_8UC1, cv::Scalar(4));
  FlowOptions o;
  o.method = static_cast<FlowMethod>(7);  // not one of its names
  try {
    compute_flow(g, g, o);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("perception.flow.method"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one of farneback|dis"), std::string::npos) << e.what();
  }
  EXPECT_THROW(compute_flow(g, cv::Mat(16, 16, CV_8UC1)), core::InputError);
}

}  // namespace
}  // namespace thicket::perception
