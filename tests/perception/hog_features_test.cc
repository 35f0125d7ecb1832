#include "thicket/perception/hog_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

FeatureFrame frame_of_gray(const cv::Mat& gray) {
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return make_feature_frame(bgr, bgr);
}

cv::Mat vertical_edge() {
  cv::Mat g(240, 320, CV_8UC1, cv::Scalar(30));
  g.colRange(168, 320).setTo(220);  // edge inside patch column 10 (x 160..175)
  return g;
}

// Shape, finiteness and determinism: feature_group_contract_test.cc.
TEST(HogFeatures, RegionDescriptorsHaveAtMostUnitNorm) {
  const PatchGrid grid(320, 240);
  const HogFeatures hog;
  cv::Mat g(240, 320, CV_8UC1);
  cv::RNG rng(4);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.5);
  cv::Mat a;
  hog.compute(frame_of_gray(g), grid, a);
  ASSERT_EQ(a.cols, 3 * 36);
  for (int p = 0; p < a.rows; ++p) {
    for (int r = 0; r < kRegionCount; ++r) {
      EXPECT_LE(cv::norm(a.row(p).colRange(36 * r, 36 * (r + 1))), 1.0 + 1e-5);
    }
  }
}

TEST(HogFeatures, VerticalEdgeVotesForHorizontalGradients) {
  const PatchGrid grid(320, 240);
  const HogFeatures hog;
  cv::Mat f;
  hog.compute(frame_of_gray(vertical_edge()), grid, f);
  // The 190-level step gives 95 grey/px on x = 167 (left cell or half) and x = 168 (right):
  // one pixel column of 95 in each of the four cells of the region. In the patch (8 px cells)
  // and the column (8 px halves) that is a mean of 95 / 8 per pixel, in the wide column
  // (24 px halves) 95 / 24.
  const float patch_mean = 95.0f / 8, wide_mean = 95.0f / 24;
  const float expected[3] = {patch_mean / std::sqrt(4 * patch_mean * patch_mean + 1),
                             patch_mean / std::sqrt(4 * patch_mean * patch_mean + 1),
                             wide_mean / std::sqrt(4 * wide_mean * wide_mean + 1)};
  for (int row = 0; row < grid.rows(); ++row) {
    const float* v = f.ptr<float>(grid.index(row, 10));
    for (int r = 0; r < kRegionCount; ++r) {
      for (int c = 0; c < 4; ++c) {
        for (int b = 0; b < 9; ++b) {
          const float want = b == 0 ? expected[r] : 0.0f;
          EXPECT_NEAR(v[36 * r + 9 * c + b], want, 1e-4) << "region " << r << " cell " << c;
        }
      }
    }
  }
  EXPECT_EQ(cv::norm(f.row(grid.index(2, 3)), cv::NORM_INF), 0.0);  // far from the edge
}

TEST(HogFeatures, HorizontalEdgeVotesForVerticalGradients) {
  // 90 degrees lies half-way between the centres of bins 4 (80) and 5 (100).
  const PatchGrid grid(320, 240);
  const HogFeatures hog;
  cv::Mat g(240, 320, CV_8UC1, cv::Scalar(200));
  g.rowRange(0, 104).setTo(20);  // gradient on y = 103 and 104, in both cell rows of patch row 6
  cv::Mat f;
  hog.compute(frame_of_gray(g), grid, f);
  const float* v = f.ptr<float>(grid.index(6, 4));
  for (int c = 0; c < 4; ++c) {
    for (int b = 0; b < 9; ++b) {
      if (b == 4 || b == 5) {
        EXPECT_GT(v[9 * c + b], 0.1f);
        EXPECT_NEAR(v[9 * c + b], v[9 * c + 4], 1e-3);
      } else {
        EXPECT_NEAR(v[9 * c + b], 0.0f, 1e-4);
      }
    }
  }
}

TEST(HogFeatures, ConstantImageGivesZeros) {
  const PatchGrid grid(320, 240);
  const HogFeatures hog;
  cv::Mat f;
  hog.compute(frame_of_gray(cv::Mat(240, 320, CV_8UC1, cv::Scalar(140))), grid, f);
  EXPECT_TRUE(cv::checkRange(f));
  EXPECT_EQ(cv::norm(f, cv::NORM_INF), 0.0);
}

// Brute force over each region's pixels: centred differences (mirrored border), linear votes,
// halves of the region as cells, L2 normalisation with the floor.
std::vector<double> reference_descriptor(const cv::Mat& g, cv::Rect region, double floor) {
  auto px = [&](int x, int y) {
    x = x < 0 ? -x : x >= g.cols ? 2 * g.cols - 2 - x : x;
    y = y < 0 ? -y : y >= g.rows ? 2 * g.rows - 2 - y : y;
    return static_cast<double>(g.at<uchar>(y, x));
  };
  std::vector<double> v(36, 0.0);
  for (int y = region.y; y < region.y + region.height; ++y) {
    for (int x = region.x; x < region.x + region.width; ++x) {
      const double gx = (px(x + 1, y) - px(x - 1, y)) / 2, gy = (px(x, y + 1) - px(x, y - 1)) / 2;
      const double m = std::hypot(gx, gy);
      if (m == 0) continue;
      double deg = std::atan2(gy, gx) * 180 / std::numbers::pi;
      while (deg < 0) deg += 180;
      while (deg >= 180) deg -= 180;
      const double t = deg / 20;
      const int b0 = static_cast<int>(t) % 9, b1 = (b0 + 1) % 9;
      const int cell = 2 * (y - region.y >= region.height / 2) + (x - region.x >= region.width / 2);
      v[9 * cell + b0] += m * (1 - (t - std::floor(t)));
      v[9 * cell + b1] += m * (t - std::floor(t));
    }
  }
  double norm2 = 0;
  for (double& e : v) {
    e /= (region.width / 2) * (region.height / 2);
    norm2 += e * e;
  }
  for (double& e : v) e /= std::sqrt(norm2 + floor * floor);
  return v;
}

TEST(HogFeatures, MatchesBruteForceOnEveryRegion) {
  const PatchGrid grid(96, 64, {16});
  cv::Mat g(64, 96, CV_8UC1);
  cv::RNG rng(8);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  const HogFeatures hog;
  cv::Mat f;
  hog.compute(frame_of_gray(g), grid, f);
  for (int p = 0; p < grid.patch_count(); ++p) {
    const auto regions = grid.regions(p);
    for (int r = 0; r < kRegionCount; ++r) {
      const std::vector<double> want = reference_descriptor(g, regions[r], 1.0);
      // cartToPolar's angles are good to about 0.3 degrees: a small share of a vote moves.
      for (int j = 0; j < 36; ++j) {
        EXPECT_NEAR(f.at<float>(p, 36 * r + j), want[j], 0.01) << "patch " << p << " r " << r;
      }
    }
  }
}

TEST(HogFeatures, OneCellPerSide) {
  HogOptions o;
  o.cells_per_side = 1;
  const HogFeatures hog(o);
  EXPECT_EQ(hog.region_dims(), 9);
  const PatchGrid grid(320, 240);
  cv::Mat f;
  hog.compute(frame_of_gray(vertical_edge()), grid, f);
  // Patch: two pixel columns of 95 over 16 x 16 px: mean 2 * 95 / 16 in bin 0.
  const float mean = 2 * 95.0f / 16;
  EXPECT_NEAR(f.at<float>(grid.index(5, 10), 0), mean / std::sqrt(mean * mean + 1), 1e-4);
  for (int b = 1; b < 9; ++b) EXPECT_NEAR(f.at<float>(grid.index(5, 10), b), 0.0f, 1e-4);
}

// A frame of another size: feature_group_contract_test.cc.
TEST(HogFeatures, BadOptionsAndPatchSizesAreErrors) {
  HogOptions o;
  o.cells_per_side = 3;
  EXPECT_THROW(HogFeatures{o}, core::InputError);
  o = {};
  o.bins = 1;
  EXPECT_THROW(HogFeatures{o}, core::InputError);
  o = {};
  o.norm_floor = 0;
  EXPECT_THROW(HogFeatures{o}, core::InputError);
  // 2 cells per side need an even patch.
  const HogFeatures hog;
  cv::Mat f;
  EXPECT_THROW(hog.compute(frame_of_gray(cv::Mat(45, 45, CV_8UC1, cv::Scalar(0))),
                           PatchGrid(45, 45, {15}), f),
               core::InputError);
}

}  // namespace
}  // namespace thicket::perception
