#include "thicket/sim/imu.h"

#include <cmath>

#include "thicket/core/config.h"

namespace thicket::sim {
namespace {

core::Vec3 gaussian3(core::Rng& rng, double sigma) {
  if (sigma == 0.0) return core::Vec3::Zero();
  std::normal_distribution<double> n(0.0, sigma);
  const double x = n(rng), y = n(rng), z = n(rng);
  return core::Vec3(x, y, z);
}

}  // namespace

void describe(core::ConfigSchema& s, const std::string& p, ImuOptions& o) {
  s.add(p + ".rate_hz", &o.rate_hz, "Hz", "sample rate; sets the per-sample white-noise sigma")
      .min(0, true)
      .max(1000);
  s.add(p + ".gyro_noise_density_rad_s_sqrt_hz", &o.gyro_noise_density_rad_s_sqrt_hz,
        "rad/s/sqrt(Hz)", "gyroscope white-noise density")
      .min(0);
  s.add(p + ".gyro_bias_random_walk_rad_s2_sqrt_hz", &o.gyro_bias_random_walk_rad_s2_sqrt_hz,
        "rad/s^2/sqrt(Hz)", "gyroscope bias random-walk density")
      .min(0);
  s.add(p + ".accel_noise_density_m_s2_sqrt_hz", &o.accel_noise_density_m_s2_sqrt_hz,
        "m/s^2/sqrt(Hz)", "accelerometer white-noise density")
      .min(0);
  s.add(p + ".accel_bias_random_walk_m_s3_sqrt_hz", &o.accel_bias_random_walk_m_s3_sqrt_hz,
        "m/s^3/sqrt(Hz)", "accelerometer bias random-walk density")
      .min(0);
  s.add(p + ".gyro_initial_bias_sigma_rad_s", &o.gyro_initial_bias_sigma_rad_s, "rad/s",
        "std dev of each gyroscope bias at start")
      .min(0);
  s.add(p + ".accel_initial_bias_sigma_m_s2", &o.accel_initial_bias_sigma_m_s2, "m/s^2",
        "std dev of each accelerometer bias at start")
      .min(0);
  s.add(p + ".gravity_m_s2", &o.gravity_m_s2, "m/s^2", "magnitude of gravity along world -z")
      .min(0, true)
      .max(20);
}

Imu::Imu(const ImuOptions& opts, core::Rng& rng) : opts_(opts) {
  b_gyro_ = gaussian3(rng, opts_.gyro_initial_bias_sigma_rad_s);
  b_accel_ = gaussian3(rng, opts_.accel_initial_bias_sigma_m_s2);
}

double Imu::gyro_sigma_rad_s() const {
  return opts_.gyro_noise_density_rad_s_sqrt_hz * std::sqrt(opts_.rate_hz);
}

double Imu::accel_sigma_m_s2() const {
  return opts_.accel_noise_density_m_s2_sqrt_hz * std::sqrt(opts_.rate_hz);
}

core::ImuSample Imu::measure(core::Seconds t_s, const core::Pose& T_world_body,
                             const core::Vec3& omega_body_rad_s, const core::Vec3& a_world_m_s2,
                             core::Rng& rng) {
  if (has_last_) {
    const double dt = std::max(0.0, t_s - last_t_s_);
    const double sq = std::sqrt(dt);
    b_gyro_ += gaussian3(rng, opts_.gyro_bias_random_walk_rad_s2_sqrt_hz * sq);
    b_accel_ += gaussian3(rng, opts_.accel_bias_random_walk_m_s3_sqrt_hz * sq);
  }
  has_last_ = true;
  last_t_s_ = t_s;

  const core::Vec3 g_world(0, 0, -opts_.gravity_m_s2);
  const core::Mat3 R_world_body = T_world_body.linear();
  core::ImuSample out;
  out.t_s = t_s;
  out.gyro_rad_s = omega_body_rad_s + b_gyro_ + gaussian3(rng, gyro_sigma_rad_s());
  out.accel_m_s2 = R_world_body.transpose() * (a_world_m_s2 - g_world) + b_accel_ +
                   gaussian3(rng, accel_sigma_m_s2());
  return out;
}

core::ImuSample Imu::measure(const VehicleState& state, core::Rng& rng) {
  return measure(state.t_s, state.T_world_body, state.omega_body_rad_s, state.a_world_m_s2, rng);
}

}  // namespace thicket::sim
