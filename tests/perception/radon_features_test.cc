#include "thicket/perception/radon_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

FeatureFrame radon_frame_of_gray(const cv::Mat& gray) {
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return make_feature_frame(bgr, bgr);
}

cv::Mat textured_gray(int w, int h, int seed) {
  cv::Mat g(h, w, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.5);
  cv::line(g, {20, 10}, {300, 200}, cv::Scalar(255), 3);
  cv::rectangle(g, {100, 50}, {140, 230}, cv::Scalar(10), cv::FILLED);
  return g;
}

// Index of the largest max_1 over the angles of region r of patch p.
int strongest_angle(const cv::Mat& f, int p, int r, int angles) {
  int best = 0;
  for (int k = 1; k < angles; ++k) {
    if (f.at<float>(p, r * 2 * angles + 2 * k) > f.at<float>(p, r * 2 * angles + 2 * best)) {
      best = k;
    }
  }
  return best;
}

// Shape, finiteness and determinism: feature_group_contract_test.cc.
TEST(RadonFeatures, LargestFirstAtEveryAngle) {
  const PatchGrid grid(320, 240);
  const RadonFeatures radon;
  cv::Mat a;
  radon.compute(radon_frame_of_gray(textured_gray(320, 240, 7)), grid, a);
  ASSERT_EQ(a.cols, 3 * 30);
  for (int p = 0; p < a.rows; ++p) {
    for (int j = 0; j < a.cols; j += 2) EXPECT_GE(a.at<float>(p, j), a.at<float>(p, j + 1));
  }
}

TEST(RadonFeatures, AnglesStartAtVerticalLines) {
  const RadonFeatures radon;
  EXPECT_DOUBLE_EQ(radon.angle_deg(0), 90.0);
  EXPECT_DOUBLE_EQ(radon.angle_deg(1), 102.0);
  EXPECT_DOUBLE_EQ(radon.angle_deg(8), 6.0);
  EXPECT_DOUBLE_EQ(radon.angle_deg(14), 78.0);
}

TEST(RadonFeatures, VerticalEdgeIsStrongestAlongTheEdge) {
  const PatchGrid grid(320, 240);
  cv::Mat g(240, 320, CV_8UC1, cv::Scalar(30));
  g.colRange(168, 320).setTo(220);  // edge inside patch column 10 (x 160..175)
  const FeatureFrame frame = radon_frame_of_gray(g);
  for (const int angles : {15, 12, 4}) {
    RadonOptions o;
    o.angles = angles;
    const RadonFeatures radon(o);
    const int d = radon.region_dims();
    cv::Mat f;
    radon.compute(frame, grid, f);
    for (int row = 0; row < grid.rows(); ++row) {
      const int p = grid.index(row, 10);
      for (int r = 0; r < kRegionCount; ++r) {
        EXPECT_EQ(strongest_angle(f, p, r, angles), 0) << angles << " angles, region " << r;
      }
      // Sobel/8 of a 190-level step is 95 grey/px on each of the two columns beside it; the
      // line along the edge (angle 0, vertical) holds one of them over the whole region: 95 in
      // patch, column and wide column alike.
      for (int r = 0; r < kRegionCount; ++r) {
        EXPECT_NEAR(f.at<float>(p, r * d), 95.0f, 1e-3);
        EXPECT_NEAR(f.at<float>(p, r * d + 1), 95.0f, 1e-3);
      }
    }
    // Far from the edge there is nothing.
    EXPECT_EQ(cv::norm(f.row(grid.index(3, 2)), cv::NORM_INF), 0.0);
  }
  // Across the edge (horizontal lines, angle 6 of 12) each line crosses both columns once.
  RadonOptions o;
  o.angles = 12;
  const RadonFeatures radon(o);
  ASSERT_DOUBLE_EQ(radon.angle_deg(6), 0.0);
  cv::Mat f;
  radon.compute(frame, grid, f);
  EXPECT_NEAR(f.at<float>(grid.index(4, 10), 2 * 6), 2 * 95.0f / 16, 1e-3);
}

TEST(RadonFeatures, HorizontalEdgeIsStrongestAlongRows) {
  const PatchGrid grid(320, 240);
  cv::Mat g(240, 320, CV_8UC1, cv::Scalar(200));
  g.rowRange(0, 100).setTo(20);  // edge inside patch row 6 (y 96..111)
  RadonOptions o;
  o.angles = 12;  // angle 6 is 0 degrees (rows)
  const RadonFeatures radon(o);
  cv::Mat f;
  radon.compute(radon_frame_of_gray(g), grid, f);
  const int p = grid.index(6, 4);
  EXPECT_EQ(strongest_angle(f, p, 0, 12), 6);
  EXPECT_NEAR(f.at<float>(p, 2 * 6), 90.0f, 1e-3);  // Sobel/8 of a 180-level step
  // With 15 angles the nearest to horizontal are 174 and 6 degrees (angles 7 and 8).
  const RadonFeatures radon15;
  radon15.compute(radon_frame_of_gray(g), grid, f);
  const int k = strongest_angle(f, p, 0, 15);
  EXPECT_TRUE(k == 7 || k == 8) << "strongest at angle " << k;
}

TEST(RadonFeatures, IntensityProjectionsMatchRowAndColumnMeans) {
  // At 0 and 90 degrees the lines are the region's rows and columns: the features are the
  // two largest row means and column means (brute force over each region).
  const PatchGrid grid(96, 64, {16});
  RadonOptions o;
  o.angles = 2;
  o.source = RadonSource::kIntensity;
  const RadonFeatures radon(o);
  const cv::Mat g = textured_gray(96, 64, 3);
  cv::Mat f;
  radon.compute(radon_frame_of_gray(g), grid, f);
  cv::Mat gf;
  g.convertTo(gf, CV_32F);
  auto two_largest = [](cv::Mat means) {
    std::vector<float> v(means.begin<float>(), means.end<float>());
    std::sort(v.begin(), v.end(), std::greater<>());
    return std::pair{v[0], v[1]};
  };
  for (int p = 0; p < grid.patch_count(); ++p) {
    const auto regions = grid.regions(p);
    for (int r = 0; r < kRegionCount; ++r) {
      cv::Mat row_means, col_means;
      cv::reduce(gf(regions[r]), row_means, 1, cv::REDUCE_AVG);
      cv::reduce(gf(regions[r]), col_means, 0, cv::REDUCE_AVG);
      const auto [r1, r2] = two_largest(row_means);
      const auto [c1, c2] = two_largest(col_means);
      // Angle 0 is 90 degrees (columns), angle 1 is 0 degrees (rows).
      EXPECT_NEAR(f.at<float>(p, 4 * r + 0), c1, 1e-3) << "patch " << p << " region " << r;
      EXPECT_NEAR(f.at<float>(p, 4 * r + 1), c2, 1e-3);
      EXPECT_NEAR(f.at<float>(p, 4 * r + 2), r1, 1e-3);
      EXPECT_NEAR(f.at<float>(p, 4 * r + 3), r2, 1e-3);
    }
  }
}

TEST(RadonFeatures, ConstantImageHasNoEdges) {
  const PatchGrid grid(320, 240);
  const RadonFeatures radon;
  cv::Mat f;
  radon.compute(radon_frame_of_gray(cv::Mat(240, 320, CV_8UC1, cv::Scalar(123))), grid, f);
  EXPECT_EQ(cv::norm(f, cv::NORM_INF), 0.0);
}

// A frame of another size: feature_group_contract_test.cc.
TEST(RadonFeatures, BadOptionsAreErrors) {
  RadonOptions o;
  o.angles = 0;
  EXPECT_THROW(RadonFeatures{o}, core::InputError);
  o = {};
  o.source = static_cast<RadonSource>(5);
  EXPECT_THROW(RadonFeatures{o}, core::InputError);
}

}  // namespace
}  // namespace thicket::perception
