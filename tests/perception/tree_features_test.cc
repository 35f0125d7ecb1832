#include "thicket/perception/tree_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

const cv::Scalar kBark(40, 60, 90);     // BGR, tree
const cv::Scalar kLeaves(50, 140, 70);  // BGR, not tree

cv::Mat with_noise(cv::Mat image, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(image.size(), CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(5));
  return image + noise;
}

// A classifier that has seen bark and leaves split at many places, both ways round.
std::shared_ptr<const TreePixelClassifier> bark_classifier() {
  std::vector<cv::Mat> images, masks;
  for (int i = 0; i < 8; ++i) {
    const int split = 40 + 30 * i;
    const bool tree_left = i % 2 == 0;
    cv::Mat image(240, 320, CV_8UC3, tree_left ? kLeaves : kBark);
    cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(tree_left ? 0 : 255));
    image.colRange(0, split).setTo(tree_left ? kBark : kLeaves);
    mask.colRange(0, split).setTo(tree_left ? 255 : 0);
    images.push_back(with_noise(image, i));
    masks.push_back(mask);
  }
  TreeClassifierOptions o;
  o.trees = 8;
  return std::make_shared<const TreePixelClassifier>(
      TreePixelClassifier::train(images, masks, o, 11));
}

cv::Mat compute(const TreeFeatures& g, const cv::Mat& image, const PatchGrid& grid) {
  cv::Mat out;
  g.compute(make_feature_frame(image, image), grid, out);
  return out;
}

TEST(TreeFeatures, LeftHalfTreeGivesOnesLeftZerosRight) {
  const TreeFeatures g(bark_classifier());
  EXPECT_EQ(g.name(), "tree");
  EXPECT_EQ(g.region_dims(), 2);
  EXPECT_EQ(g.dims(), 6);
  cv::Mat image(240, 320, CV_8UC3, kLeaves);
  image.colRange(0, 160).setTo(kBark);  // patch columns 0..9 are tree
  const PatchGrid grid(320, 240);
  const cv::Mat f = compute(g, with_noise(image, 99), grid);
  ASSERT_EQ(f.rows, 300);
  ASSERT_EQ(f.cols, 6);
  ASSERT_EQ(f.type(), CV_32F);
  for (int p = 0; p < grid.patch_count(); ++p) {
    const int c = grid.col_of(p);
    // Columns are uniform top to bottom, so a patch and its column agree.
    EXPECT_NEAR(f.at<float>(p, 2), f.at<float>(p, 0), 0.02) << p;
    if (c <= 8) {  // away from the edge at x = 160 by at least one patch
      EXPECT_NEAR(f.at<float>(p, 0), 1.0, 0.02) << p;  // patch mean
      EXPECT_EQ(f.at<float>(p, 1), 1.0f) << p;         // patch share above 0.5
      EXPECT_NEAR(f.at<float>(p, 2), 1.0, 0.02) << p;  // column mean
      EXPECT_EQ(f.at<float>(p, 3), 1.0f) << p;         // column share
    }
    if (c >= 11) {
      EXPECT_NEAR(f.at<float>(p, 0), 0.0, 0.02) << p;
      EXPECT_EQ(f.at<float>(p, 1), 0.0f) << p;
      EXPECT_NEAR(f.at<float>(p, 2), 0.0, 0.02) << p;
      EXPECT_EQ(f.at<float>(p, 3), 0.0f) << p;
    }
    if (c <= 7) {  // wide column
      EXPECT_NEAR(f.at<float>(p, 4), 1.0, 0.02) << p;
    }
    if (c >= 12) {
      // The patches either side of the edge are mostly what they are.
      EXPECT_NEAR(f.at<float>(p, 4), 0.0, 0.02) << p;
    }
    if (c == 9) {
      EXPECT_GT(f.at<float>(p, 1), 0.75f) << p;
    }
    if (c == 10) {
      EXPECT_LT(f.at<float>(p, 1), 0.25f) << p;
    }
  }
  // Wide column of patch column 10 spans columns 9..11: about one tree column of three.
  EXPECT_NEAR(f.at<float>(grid.index(7, 10), 4), 1.0 / 3, 0.05);
  EXPECT_NEAR(f.at<float>(grid.index(7, 10), 5), 1.0 / 3, 0.05);
  // Half of the image is tree.
  EXPECT_NEAR(cv::mean(f.col(0))[0], 0.5, 0.02);
}

TEST(TreeFeatures, TopHalfTreeGivesHalfInEveryColumn) {
  const TreeFeatures g(bark_classifier());
  cv::Mat image(240, 320, CV_8UC3, kLeaves);
  image.rowRange(0, 120).setTo(kBark);
  const PatchGrid grid(320, 240);
  const cv::Mat f = compute(g, with_noise(image, 98), grid);
  for (int p = 0; p < grid.patch_count(); ++p) {
    const int r = grid.row_of(p);
    if (r <= 6) {  // rows 0..111
      EXPECT_NEAR(f.at<float>(p, 0), 1.0, 0.02) << p;
    }
    if (r >= 8) {  // rows 128..239
      EXPECT_NEAR(f.at<float>(p, 0), 0.0, 0.02) << p;
    }
    for (int region = 1; region < kRegionCount; ++region) {
      EXPECT_NEAR(f.at<float>(p, 2 * region), 0.5, 0.03) << p;      // mean
      EXPECT_NEAR(f.at<float>(p, 2 * region + 1), 0.5, 0.03) << p;  // share
    }
  }
}

TEST(TreeFeatures, NoisySceneGivesFiniteSharesInRange) {
  const TreeFeatures g(bark_classifier());
  cv::Mat image(240, 320, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(image, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
  const PatchGrid grid(320, 240);
  const cv::Mat f = compute(g, image, grid);
  ASSERT_EQ(f.rows, grid.patch_count());
  ASSERT_EQ(f.cols, g.dims());
  for (int p = 0; p < f.rows; ++p) {
    for (int j = 0; j < f.cols; ++j) {
      const float v = f.at<float>(p, j);
      EXPECT_TRUE(std::isfinite(v) && v >= 0.0f && v <= 1.0f) << p << " " << j;
    }
  }
}

TEST(TreeFeatures, RejectsMissingClassifierAndWrongGrid) {
  EXPECT_THROW(TreeFeatures(nullptr), core::InputError);
  EXPECT_THROW(TreeFeatures(std::make_shared<const TreePixelClassifier>()), core::InputError);
  const TreeFeatures g(bark_classifier());
  const cv::Mat image(240, 320, CV_8UC3, kLeaves);
  cv::Mat out;
  EXPECT_THROW(g.compute(make_feature_frame(image, image), PatchGrid(160, 240), out),
               core::InputError);
}

}  // namespace
}  // namespace thicket::perception
