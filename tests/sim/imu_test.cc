#include "thicket/sim/imu.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::sim {
namespace {

using core::Vec3;

ImuOptions noise_free() {
  ImuOptions o;
  o.gyro_noise_density_rad_s_sqrt_hz = 0;
  o.gyro_bias_random_walk_rad_s2_sqrt_hz = 0;
  o.accel_noise_density_m_s2_sqrt_hz = 0;
  o.accel_bias_random_walk_m_s3_sqrt_hz = 0;
  o.gyro_initial_bias_sigma_rad_s = 0;
  o.accel_initial_bias_sigma_m_s2 = 0;
  return o;
}

TEST(Imu, NoiseFreeLevelAtRestReadsGravityUp) {
  core::Rng rng(1);
  Imu imu(noise_free(), rng);
  const core::Pose T = core::pose_from_xyz_ypr(Vec3(3, -2, 5), 0.7, 0, 0);  // yaw is irrelevant
  const core::ImuSample s = imu.measure(0.25, T, Vec3::Zero(), Vec3::Zero(), rng);
  EXPECT_DOUBLE_EQ(s.t_s, 0.25);
  EXPECT_NEAR(s.accel_m_s2.x(), 0, 1e-12);
  EXPECT_NEAR(s.accel_m_s2.y(), 0, 1e-12);
  EXPECT_NEAR(s.accel_m_s2.z(), 9.81, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.norm(), 0, 1e-15);
}

TEST(Imu, NoiseFreeSpecificForceInTiltedAndMovingBodies) {
  core::Rng rng(1);
  Imu imu(noise_free(), rng);
  // Pitched nose down by theta at rest: gravity reaction has a -g sin(theta) x component.
  const double theta = core::deg_to_rad(20);
  const core::Pose pitched = core::pose_from_xyz_ypr(Vec3::Zero(), 0, theta, 0);
  core::ImuSample s = imu.measure(0, pitched, Vec3(0.1, -0.2, 0.3), Vec3::Zero(), rng);
  EXPECT_NEAR(s.accel_m_s2.x(), -9.81 * std::sin(theta), 1e-12);
  EXPECT_NEAR(s.accel_m_s2.y(), 0, 1e-12);
  EXPECT_NEAR(s.accel_m_s2.z(), 9.81 * std::cos(theta), 1e-12);
  EXPECT_NEAR((s.gyro_rad_s - Vec3(0.1, -0.2, 0.3)).norm(), 0, 1e-15);
  // Free fall reads zero; level forward acceleration reads +a on x.
  s = imu.measure(0.01, core::Pose::Identity(), Vec3::Zero(), Vec3(0, 0, -9.81), rng);
  EXPECT_NEAR(s.accel_m_s2.norm(), 0, 1e-12);
  s = imu.measure(0.02, core::Pose::Identity(), Vec3::Zero(), Vec3(2, 0, 0), rng);
  EXPECT_NEAR((s.accel_m_s2 - Vec3(2, 0, 9.81)).norm(), 0, 1e-12);
}

// Sample std dev of each axis over n samples at rest, biases fixed at zero.
Vec3 noise_std(ImuOptions o, bool gyro, int n, std::uint64_t seed) {
  o.gyro_bias_random_walk_rad_s2_sqrt_hz = 0;
  o.accel_bias_random_walk_m_s3_sqrt_hz = 0;
  o.gyro_initial_bias_sigma_rad_s = 0;
  o.accel_initial_bias_sigma_m_s2 = 0;
  core::Rng rng(seed);
  Imu imu(o, rng);
  Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
  const Vec3 offset = gyro ? Vec3::Zero() : Vec3(0, 0, 9.81);
  for (int i = 0; i < n; ++i) {
    const core::ImuSample s =
        imu.measure(i * imu.period_s(), core::Pose::Identity(), Vec3::Zero(), Vec3::Zero(), rng);
    const Vec3 x = (gyro ? s.gyro_rad_s : s.accel_m_s2) - offset;
    sum += x;
    sum2 += x.cwiseProduct(x);
  }
  const Vec3 mean = sum / n;
  return (sum2 / n - mean.cwiseProduct(mean)).cwiseSqrt();
}

TEST(Imu, WhiteNoiseStdIsDensityTimesSqrtRate) {
  for (double rate : {500.0, 100.0}) {
    ImuOptions o;
    o.rate_hz = rate;
    const double gyro_expected = o.gyro_noise_density_rad_s_sqrt_hz * std::sqrt(rate);
    const double accel_expected = o.accel_noise_density_m_s2_sqrt_hz * std::sqrt(rate);
    const Vec3 g = noise_std(o, true, 20000, 7);
    const Vec3 a = noise_std(o, false, 20000, 8);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(g[i] / gyro_expected, 1.0, 0.03) << "rate " << rate << " axis " << i;
      EXPECT_NEAR(a[i] / accel_expected, 1.0, 0.03) << "rate " << rate << " axis " << i;
    }
  }
}

// Variance of the gyro bias (pooled over axes and runs) at the given times.
std::vector<double> bias_variance(double rate_hz, const std::vector<double>& times_s, int runs) {
  ImuOptions o = noise_free();
  o.rate_hz = rate_hz;
  o.gyro_bias_random_walk_rad_s2_sqrt_hz = 0.01;
  std::vector<double> sum2(times_s.size(), 0.0);
  for (int r = 0; r < runs; ++r) {
    core::Rng rng(1000 + r);
    Imu imu(o, rng);
    std::size_t next = 0;
    for (int k = 0; next < times_s.size(); ++k) {
      const double t = k / rate_hz;
      const core::ImuSample s =
          imu.measure(t, core::Pose::Identity(), Vec3::Zero(), Vec3::Zero(), rng);
      if (std::abs(t - times_s[next]) < 0.5 / rate_hz) {
        EXPECT_NEAR((s.gyro_rad_s - imu.gyro_bias_rad_s()).norm(), 0, 1e-15);
        sum2[next++] += s.gyro_rad_s.squaredNorm();
      }
    }
  }
  for (double& v : sum2) v /= 3.0 * runs;
  return sum2;
}

TEST(Imu, BiasRandomWalkVarianceGrowsLinearlyInTime) {
  const double sigma2 = 0.01 * 0.01;
  const std::vector<double> times{0.05, 0.2};
  const std::vector<double> v500 = bias_variance(500, times, 2000);
  EXPECT_NEAR(v500[0] / (sigma2 * 0.05), 1.0, 0.08);
  EXPECT_NEAR(v500[1] / (sigma2 * 0.2), 1.0, 0.08);
  EXPECT_NEAR(v500[1] / v500[0], 4.0, 0.4);
  // The walk depends on elapsed time, not on the number of samples.
  const std::vector<double> v100 = bias_variance(100, times, 2000);
  EXPECT_NEAR(v100[1] / (sigma2 * 0.2), 1.0, 0.08);
}

TEST(Imu, InitialBiasIsDrawnWithItsSigma) {
  ImuOptions o = noise_free();
  o.gyro_initial_bias_sigma_rad_s = 0.02;
  double sum2 = 0;
  const int runs = 3000;
  for (int r = 0; r < runs; ++r) {
    core::Rng rng(r);
    Imu imu(o, rng);
    sum2 += imu.gyro_bias_rad_s().squaredNorm();
    EXPECT_EQ(imu.accel_bias_m_s2().norm(), 0.0);
  }
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * runs)) / 0.02, 1.0, 0.04);
}

TEST(Imu, SameSeedGivesIdenticalSamplesAndDifferentSeedsDiffer) {
  auto run = [](std::uint64_t seed) {
    core::Rng rng(seed);
    Imu imu(ImuOptions{}, rng);
    std::vector<core::ImuSample> out;
    for (int i = 0; i < 100; ++i) {
      out.push_back(imu.measure(i * 0.002, core::pose_from_xyz_ypr(Vec3::Zero(), 0.1 * i, 0, 0),
                                Vec3(0, 0, 0.1), Vec3(0.5, 0, 0), rng));
    }
    return out;
  };
  const auto a = run(42), b = run(42), c = run(43);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].gyro_rad_s, b[i].gyro_rad_s);
    EXPECT_EQ(a[i].accel_m_s2, b[i].accel_m_s2);
    differs = differs || a[i].gyro_rad_s != c[i].gyro_rad_s;
  }
  EXPECT_TRUE(differs);
}

TEST(Imu, DescribeRegistersEveryFieldWithRules) {
  ImuOptions o;
  core::ConfigSchema s;
  describe(s, "sim.imu", o);
  EXPECT_EQ(s.entries().size(), 8u);
  EXPECT_NO_THROW(s.validate());
  s.set("sim.imu.rate_hz=200");
  EXPECT_EQ(o.rate_hz, 200);
  o.rate_hz = 2000;
  EXPECT_THROW(s.validate(), core::ConfigError);
  o.rate_hz = 500;
  o.gyro_noise_density_rad_s_sqrt_hz = -1;
  EXPECT_THROW(s.validate(), core::ConfigError);
}

}  // namespace
}  // namespace thicket::sim
