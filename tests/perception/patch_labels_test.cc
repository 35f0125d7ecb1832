#include "thicket/perception/patch_labels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

TEST(PatchLabels, QuantileOfEachPatchCappedAtMaxRange) {
  const PatchGrid grid(32, 16, {16});  // two patches
  cv::Mat depth(16, 32, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  // Left patch: a quarter at 3 m (a trunk), the rest 12 m.
  depth(cv::Rect(0, 0, 16, 16)).setTo(12.0f);
  depth(cv::Rect(0, 0, 4, 16)).setTo(3.0f);
  PatchLabelOptions o;
  o.quantile = 0.25;
  o.max_depth_m = 30.0;
  auto labels = patch_depth_labels(depth, grid, o);
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_FLOAT_EQ(labels[0], 3.0f);   // the nearest quarter wins
  EXPECT_FLOAT_EQ(labels[1], 30.0f);  // sky is capped
  o.quantile = 0.5;
  labels = patch_depth_labels(depth, grid, o);
  EXPECT_FLOAT_EQ(labels[0], 12.0f);
}

TEST(PatchLabels, TooFewValidPixelsGivesNoLabel) {
  const PatchGrid grid(16, 16, {16});
  cv::Mat depth(16, 16, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  depth(cv::Rect(0, 0, 16, 2)).setTo(5.0f);  // 1/8 valid
  PatchLabelOptions o;
  o.min_valid_fraction = 0.25;
  EXPECT_TRUE(std::isnan(patch_depth_labels(depth, grid, o)[0]));
  o.min_valid_fraction = 0.1;
  EXPECT_FLOAT_EQ(patch_depth_labels(depth, grid, o)[0], 5.0f);
}

TEST(PatchLabels, WrongSizeIsAnError) {
  EXPECT_THROW(patch_depth_labels(cv::Mat(10, 10, CV_32F), PatchGrid(16, 16, {16})),
               core::InputError);
}

}  // namespace
}  // namespace thicket::perception
