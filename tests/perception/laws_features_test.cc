#include "thicket/perception/laws_features.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <string>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

int mask_index(const std::string& name) {
  const auto& names = LawsFeatures::mask_names();
  for (int m = 0; m < LawsFeatures::kMasks; ++m) {
    if (name == names[m]) return m;
  }
  ADD_FAILURE() << "no mask " << name;
  return 0;
}

FeatureFrame frame_of(const cv::Mat& bgr) { return make_feature_frame(bgr, bgr); }

FeatureFrame frame_of_gray(const cv::Mat& gray) {
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return frame_of(bgr);
}

cv::Mat random_colour(int w, int h, int seed) {
  cv::Mat bgr(h, w, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(bgr, bgr, cv::Size(3, 3), 1.0);
  return bgr;
}

// Shape, finiteness and determinism: feature_group_contract_test.cc.
TEST(LawsFeatures, ConstantImageHasNoTextureAndItsColour) {
  const PatchGrid grid(320, 240);
  const cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(10, 90, 200));
  for (const std::string space : {"bgr", "lab"}) {
    LawsOptions o;
    o.colour = core::enum_from_name<LawsColour>(space, "colour");
    const LawsFeatures laws(o);
    cv::Mat f;
    laws.compute(frame_of(bgr), grid, f);
    cv::Vec3b expected(10, 90, 200);
    if (space == "lab") {
      cv::Mat px(1, 1, CV_8UC3, cv::Scalar(10, 90, 200)), lab;
      cv::cvtColor(px, lab, cv::COLOR_BGR2Lab);
      expected = lab.at<cv::Vec3b>(0, 0);
    }
    for (int p = 0; p < grid.patch_count(); ++p) {
      for (int r = 0; r < kRegionCount; ++r) {
        const float* v = f.ptr<float>(p) + r * 12;
        for (int m = 0; m < LawsFeatures::kMasks; ++m) EXPECT_EQ(v[m], 0.0f);
        for (int ch = 0; ch < 3; ++ch) EXPECT_FLOAT_EQ(v[9 + ch], expected[ch]) << space;
      }
    }
  }
}

TEST(LawsFeatures, StripesExciteTheMaskOfTheirOrientation) {
  const PatchGrid grid(320, 240);
  const LawsFeatures laws;
  cv::Mat horizontal(240, 320, CV_8UC1);
  for (int y = 0; y < 240; ++y) horizontal.row(y).setTo((y / 3) % 2 ? 200 : 50);
  const cv::Mat vertical = horizontal.t();  // 240 x 320 transposed is 320 x 240
  cv::Mat fh, fv;
  laws.compute(frame_of_gray(horizontal), grid, fh);
  laws.compute(frame_of_gray(vertical(cv::Rect(0, 0, 240, 240)).clone()), PatchGrid(240, 240), fv);
  const int e5l5 = mask_index("E5L5"), l5e5 = mask_index("L5E5");
  const int s5l5 = mask_index("S5L5"), l5s5 = mask_index("L5S5");
  for (int p = 0; p < grid.patch_count(); ++p) {
    for (int r = 0; r < kRegionCount; ++r) {
      const float* v = fh.ptr<float>(p) + r * 12;
      // Intensity changes with y only: a mask applying E5 or S5 along x sees constant rows.
      EXPECT_GT(v[e5l5], 10.0f);
      EXPECT_GT(v[s5l5], 10.0f);
      EXPECT_NEAR(v[l5e5], 0.0f, 1e-3);
      EXPECT_NEAR(v[l5s5], 0.0f, 1e-3);
    }
  }
  for (int p = 0; p < fv.rows; ++p) {
    const float* v = fv.ptr<float>(p);
    EXPECT_GT(v[l5e5], 10.0f);
    EXPECT_GT(v[l5s5], 10.0f);
    EXPECT_NEAR(v[e5l5], 0.0f, 1e-3);
    EXPECT_NEAR(v[s5l5], 0.0f, 1e-3);
  }
}

TEST(LawsFeatures, CheckerboardExcitesOnlyRipple) {
  // A one-pixel checkerboard of 0 and 100: after removing the 15x15 mean (113 of one colour,
  // 112 of the other) it alternates +-50 * 224 / 225. L5, E5 and S5 cancel an alternating
  // sequence; R5 (unit L1 norm) passes it unchanged.
  const PatchGrid grid(64, 48, {16});
  cv::Mat g(48, 64, CV_8UC1);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) g.at<uchar>(y, x) = (x + y) % 2 ? 100 : 0;
  }
  const LawsFeatures laws;
  cv::Mat f;
  laws.compute(frame_of_gray(g), grid, f);
  const int r5r5 = mask_index("R5R5");
  for (int p = 0; p < grid.patch_count(); ++p) {
    for (int r = 0; r < kRegionCount; ++r) {
      const float* v = f.ptr<float>(p) + r * 12;
      for (int m = 0; m < LawsFeatures::kMasks; ++m) {
        EXPECT_NEAR(v[m], m == r5r5 ? 50.0f * 224 / 225 : 0.0f, 1e-3) << "mask " << m;
      }
      for (int ch = 0; ch < 3; ++ch) EXPECT_FLOAT_EQ(v[9 + ch], 50.0f);
    }
  }
}

TEST(LawsFeatures, MeanColourMatchesEachRegion) {
  const PatchGrid grid(96, 64, {16});
  const cv::Mat bgr = random_colour(96, 64, 9);
  const LawsFeatures laws;
  cv::Mat f;
  laws.compute(frame_of(bgr), grid, f);
  for (int p = 0; p < grid.patch_count(); ++p) {
    const auto regions = grid.regions(p);
    for (int r = 0; r < kRegionCount; ++r) {
      const cv::Scalar mean = cv::mean(bgr(regions[r]));
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(f.at<float>(p, r * 12 + 9 + ch), mean[ch], 1e-3);
    }
  }
}

// A frame of another size: feature_group_contract_test.cc.
TEST(LawsFeatures, BadOptionsAreErrors) {
  LawsOptions o;
  o.mean_window_px = 14;
  EXPECT_THROW(LawsFeatures{o}, core::InputError);
  o = {};
  o.colour = static_cast<LawsColour>(9);
  EXPECT_THROW(LawsFeatures{o}, core::InputError);
}

}  // namespace
}  // namespace thicket::perception
