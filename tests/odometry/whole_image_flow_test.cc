// Whole-image alignment against known shifts of a smooth texture, and its refusals.
#include "thicket/odometry/whole_image_flow.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace thicket::odometry {
namespace {

// A smooth texture made of a few long waves (periods of 25 to 100 px), sampled exactly at
// pixel + offset: a shifted copy with no interpolation error.
cv::Mat waves(int seed, cv::Point2f offset = {0, 0}) {
  cv::RNG rng(seed);
  struct Wave {
    double fx, fy, phase, amplitude;
  };
  std::vector<Wave> w(12);
  for (auto& k : w) {
    const double period = rng.uniform(25.0, 100.0), angle = rng.uniform(0.0, CV_PI);
    k = {std::cos(angle) / period, std::sin(angle) / period, rng.uniform(0.0, 2 * CV_PI),
         rng.uniform(5.0, 15.0)};
  }
  cv::Mat img(300, 300, CV_8UC1);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      double v = 128;
      for (const auto& k : w) {
        v += k.amplitude *
             std::cos(2 * CV_PI * (k.fx * (x - offset.x) + k.fy * (y - offset.y)) + k.phase);
      }
      img.at<unsigned char>(y, x) = cv::saturate_cast<unsigned char>(v);
    }
  }
  return img;
}

TEST(WholeImageFlow, FindsASubpixelShiftOfASmoothTexture) {
  // Waves of 25 px and more: a window of 15 px sees little gradient, the whole image enough.
  const cv::Mat a = waves(3);
  for (const cv::Point2f s : {cv::Point2f(2.3f, -0.7f), cv::Point2f(-5.6f, 4.2f)}) {
    const auto r = whole_image_shift(a, waves(3, s), {0, 0}, 24, 2, 20, 1.0, 0.9);
    ASSERT_TRUE(r.has_value());
    EXPECT_NEAR(r->shift_px.x, s.x, 0.01);
    EXPECT_NEAR(r->shift_px.y, s.y, 0.01);
    EXPECT_GT(r->correlation, 0.98);
  }
}

TEST(WholeImageFlow, RefusesFlatAndUnrelatedFrames) {
  const cv::Mat flat(300, 300, CV_8UC1, cv::Scalar(200));
  const cv::Mat a = waves(3), b = waves(4);
  EXPECT_FALSE(whole_image_shift(flat, flat, {0, 0}, 24, 2, 20, 1.0, 0.9).has_value());
  EXPECT_FALSE(whole_image_shift(a, b, {0, 0}, 24, 2, 20, 1.0, 0.9).has_value());
  // A border that leaves too little to align.
  EXPECT_FALSE(whole_image_shift(a, a, {0, 0}, 145, 2, 20, 1.0, 0.9).has_value());
}

}  // namespace
}  // namespace thicket::odometry
