#include "thicket/render/ground_texture.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "../support/scratch_dir.h"
#include "thicket/core/image_io.h"

namespace thicket::render {
namespace {

// The modulation's period on the ground (256 texels of 0.2913 m): two points this far apart
// have the same modulation, so that their albedos compare as their texels do.
constexpr float kModulationPeriodM = 256 * 0.2913f;

TEST(GroundTexture, AnImageGrowsToPowerOfTwoSides) {
  const auto path = test::scratch_dir() / "small.png";
  core::write_image(path.string(), cv::Mat(300, 400, CV_8UC3, cv::Scalar(90, 90, 90)));
  const GroundTexture t = GroundTexture::from_image(path.string(), 0.1, 1);
  EXPECT_EQ(t.size_px(), cv::Size(512, 512));
}

TEST(GroundTexture, AnImageBeyondTheBoundIsAveragedDownKeepingItsSizeOnTheGround) {
  // 9000 px wide at 0.01 m (90 m): dark on the left half, bright on the right.
  cv::Mat img(40, 9000, CV_8UC3, cv::Scalar(40, 40, 40));
  img.colRange(4500, 9000).setTo(cv::Scalar(200, 200, 200));
  const auto path = test::scratch_dir() / "wide.png";
  core::write_image(path.string(), img);
  const GroundTexture t = GroundTexture::from_image(path.string(), 0.01, 1);
  EXPECT_EQ(t.size_px(), cv::Size(GroundTexture::kMaxImageSidePx, 64));
  // The halves stay where they were on the ground: 10 m is dark, 10 m + a period bright.
  const float x_dark = 10, x_bright = 10 + kModulationPeriodM, y = -0.2f;
  ASSERT_GT(x_bright, 45 + 1);
  ASSERT_LT(x_bright, 90 - 1);
  const Vec3 dark = t.albedo(x_dark, y, 0.001), bright = t.albedo(x_bright, y, 0.001);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(bright[k] / dark[k], 200.0 / 40.0, 0.05);
  // The boundary stays at 45 m, within a few texels (0.011 m each).
  const double left = t.albedo(45 - 0.05, y, 0.001)[0], right = t.albedo(45 + 0.05, y, 0.001)[0];
  EXPECT_NEAR(right / left, 200.0 / 40.0, 0.25);
}

TEST(GroundTexture, AnImageUnmodulatedKeepsItsOwnTexels) {
  const auto path = test::scratch_dir() / "grey.png";
  core::write_image(path.string(), cv::Mat(64, 64, CV_8UC3, cv::Scalar(100, 100, 100)));
  const GroundTexture plain = GroundTexture::from_image(path.string(), 0.1, 1, false);
  const GroundTexture modulated = GroundTexture::from_image(path.string(), 0.1, 1, true);
  double lo = 1e9, hi = 0;
  for (int i = 0; i < 50; ++i) {
    const float x = 1.37f * static_cast<float>(i), y = -0.71f * static_cast<float>(i);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(plain.albedo(x, y, 0.01)[k], 100.0 / 255.0, 1e-6);
    lo = std::min(lo, modulated.albedo(x, y, 0.01)[0]);
    hi = std::max(hi, modulated.albedo(x, y, 0.01)[0]);
  }
  EXPECT_GT(hi / lo, 1.2);  // the modulation varies the brightness by more than a fifth
}

}  // namespace
}  // namespace thicket::render
