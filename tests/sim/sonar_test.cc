#include "thicket/sim/sonar.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::sim {
namespace {

using core::Vec3;

SonarOptions noise_free() {
  SonarOptions o;
  o.noise_sigma_m = 0;
  return o;
}

core::Pose at(double x, double y, double z, double yaw = 0, double pitch = 0, double roll = 0) {
  return core::pose_from_xyz_ypr(Vec3(x, y, z), yaw, pitch, roll);
}

TEST(Sonar, LevelOverFlatGroundReadsHeight) {
  const world::Ground ground;
  const Sonar sonar(noise_free());
  core::Rng rng(1);
  for (double h : {0.3, 1.0, 2.5, 5.9}) {
    const core::SonarReading r = sonar.measure(at(4, -7, h, 1.2), ground, rng, 3.0);
    ASSERT_TRUE(r.valid) << h;
    EXPECT_NEAR(r.range_m, h, 1e-6);  // single precision, as sensor_msgs/Range
    EXPECT_DOUBLE_EQ(r.t_s, 3.0);
  }
}

TEST(Sonar, TiltedBeamReadsSlantRange) {
  const world::Ground ground;
  const Sonar sonar(noise_free());
  core::Rng rng(1);
  const double h = 2.0;
  for (double deg : {10.0, 25.0, 40.0}) {
    const double phi = core::deg_to_rad(deg);
    const auto rolled = sonar.measure(at(0, 0, h, 0, 0, phi), ground, rng, 0);
    const auto pitched = sonar.measure(at(0, 0, h, 0.5, -phi, 0), ground, rng, 0);
    ASSERT_TRUE(rolled.valid && pitched.valid);
    EXPECT_NEAR(rolled.range_m, h / std::cos(phi), 1e-6) << deg;
    EXPECT_NEAR(pitched.range_m, h / std::cos(phi), 1e-6) << deg;
  }
}

TEST(Sonar, BeyondMaxRangeOrPointingUpIsInvalid) {
  const world::Ground ground;
  const Sonar sonar(noise_free());
  core::Rng rng(1);
  EXPECT_TRUE(sonar.measure(at(0, 0, 5.99), ground, rng, 0).valid);
  EXPECT_FALSE(sonar.measure(at(0, 0, 6.01), ground, rng, 0).valid);
  // Tilt makes the slant range exceed the maximum: 5 / cos(40 deg) = 6.5 m.
  EXPECT_FALSE(sonar.measure(at(0, 0, 5, 0, 0, core::deg_to_rad(40)), ground, rng, 0).valid);
  EXPECT_FALSE(sonar.measure(at(0, 0, 1, 0, 0, core::deg_to_rad(90)), ground, rng, 0).valid);
  EXPECT_FALSE(sonar.measure(at(0, 0, 1, 0, 0, core::deg_to_rad(180)), ground, rng, 0).valid);
  EXPECT_FALSE(sonar.measure(at(0, 0, -1), ground, rng, 0).valid);  // below the ground
}

TEST(Sonar, DeadZoneReadsMinimumRange) {
  const world::Ground ground;
  const Sonar sonar(noise_free());
  core::Rng rng(1);
  const auto r = sonar.measure(at(0, 0, 0.05), ground, rng, 0);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.range_m, static_cast<double>(0.15f));
}

TEST(Sonar, UndulatingGroundReadsHeightAboveTheSurfaceBelow) {
  world::GroundOptions g;
  g.undulation_m = 0.8;
  g.wavelength_m = 20;
  const world::Ground ground(g, 5);
  const Sonar sonar(noise_free());
  core::Rng rng(1);
  int varied = 0;
  for (int i = 0; i < 20; ++i) {
    const double x = 1.7 * i, y = -0.9 * i;
    const auto r = sonar.measure(at(x, y, 3.0, 0.3 * i), ground, rng, 0);
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.range_m, 3.0 - ground.height(x, y), 1e-6);
    varied += std::abs(ground.height(x, y)) > 0.1;
  }
  EXPECT_GT(varied, 5);  // the test does exercise a non-flat surface
}

TEST(Sonar, NoiseHasItsSigmaAndZeroMean) {
  const world::Ground ground;
  const Sonar sonar(SonarOptions{});
  core::Rng rng(9);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double e = sonar.measure(at(0, 0, 2.0), ground, rng, 0).range_m - 2.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0, 4 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean) / 0.01, 1.0, 0.03);
}

TEST(Sonar, SameSeedSameReadings) {
  const world::Ground ground;
  const Sonar sonar(SonarOptions{});
  core::Rng a(3), b(3), c(4);
  const core::Pose T = at(0, 0, 1.5);
  const double ra = sonar.measure(T, ground, a, 0).range_m;
  EXPECT_EQ(ra, sonar.measure(T, ground, b, 0).range_m);
  EXPECT_NE(ra, sonar.measure(T, ground, c, 0).range_m);
}

TEST(Sonar, DescribeChecksRangeOrder) {
  SonarOptions o;
  core::ConfigSchema s;
  describe(s, "sim.sonar", o);
  EXPECT_EQ(s.entries().size(), 4u);
  EXPECT_NO_THROW(s.validate());
  o.min_range_m = 7;
  try {
    s.validate();
    FAIL() << "min_range_m > max_range_m accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.sonar.min_range_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicket::sim
