#include "thicket/perception/patch_grid.h"

#include <gtest/gtest.h>

#include "thicket/core/errors.h"
#include "thicket/perception/feature_group.h"

namespace thicket::perception {
namespace {

TEST(PatchGrid, DefaultIsTwentyByFifteen) {
  const PatchGrid g(320, 240);
  EXPECT_EQ(g.cols(), 20);
  EXPECT_EQ(g.rows(), 15);
  EXPECT_EQ(g.patch_count(), 300);
  EXPECT_EQ(g.patch_rect(g.index(2, 3)), cv::Rect(48, 32, 16, 16));
}

TEST(PatchGrid, RegionsAreClippedAtTheBorder) {
  const PatchGrid g(320, 240);
  const auto left = g.regions(g.index(5, 0));
  EXPECT_EQ(left[1], cv::Rect(0, 0, 16, 240));
  EXPECT_EQ(left[2], cv::Rect(0, 0, 32, 240));
  const auto mid = g.regions(g.index(5, 7));
  EXPECT_EQ(mid[2], cv::Rect(96, 0, 48, 240));
  const auto right = g.regions(g.index(0, 19));
  EXPECT_EQ(right[2], cv::Rect(288, 0, 32, 240));
}

TEST(PatchGrid, SizeNotAMultipleIsAnError) {
  EXPECT_THROW(PatchGrid(321, 240), core::InputError);
  PatchGridOptions o;
  o.patch_px = 0;
  EXPECT_THROW(PatchGrid(320, 240, o), core::InputError);
}

TEST(PoolOverRegions, MatchesDirectStatisticsOverTheRegion) {
  const PatchGrid g(64, 32, {16});  // 4 x 2 patches
  cv::Mat image(32, 64, CV_32F);
  cv::randu(image, -5.0, 5.0);
  cv::Mat per_patch(g.patch_count(), 3, CV_32F);
  for (int p = 0; p < g.patch_count(); ++p) {
    double lo, hi;
    cv::minMaxLoc(image(g.patch_rect(p)), &lo, &hi);
    per_patch.at<float>(p, 0) = static_cast<float>(cv::mean(image(g.patch_rect(p)))[0]);
    per_patch.at<float>(p, 1) = static_cast<float>(lo);
    per_patch.at<float>(p, 2) = static_cast<float>(hi);
  }
  const cv::Mat pooled = pool_over_regions(per_patch, g, {Pool::kMean, Pool::kMin, Pool::kMax});
  ASSERT_EQ(pooled.cols, 9);
  for (int p = 0; p < g.patch_count(); ++p) {
    const auto regions = g.regions(p);
    for (int r = 0; r < kRegionCount; ++r) {
      double lo, hi;
      cv::minMaxLoc(image(regions[r]), &lo, &hi);
      EXPECT_NEAR(pooled.at<float>(p, 3 * r), cv::mean(image(regions[r]))[0], 1e-5);
      EXPECT_FLOAT_EQ(pooled.at<float>(p, 3 * r + 1), static_cast<float>(lo));
      EXPECT_FLOAT_EQ(pooled.at<float>(p, 3 * r + 2), static_cast<float>(hi));
    }
  }
}

TEST(FeatureFrame, RejectsMismatchedImages) {
  const cv::Mat a(240, 320, CV_8UC3, cv::Scalar::all(10)), b(120, 160, CV_8UC3);
  EXPECT_THROW(make_feature_frame(a, b), core::InputError);
  EXPECT_THROW(make_feature_frame(a, cv::Mat()), core::InputError);
  EXPECT_THROW(make_feature_frame(a, cv::Mat(240, 320, CV_8UC1)), core::InputError);
  EXPECT_EQ(make_feature_frame(a, a).gray.type(), CV_8UC1);
}

}  // namespace
}  // namespace thicket::perception
