// A MEMS IMU: gyroscope and accelerometer with white noise and random-walk biases, after the
// continuous-time model and its discretisation in the Kalibr "IMU Noise Model" wiki
// (github.com/ethz-asl/kalibr/wiki/IMU-Noise-Model; Furgale, Rehder, Siegwart, IROS 2013):
//   gyro  = omega_body + b_g + n_g,                 n_g ~ N(0, (sigma_g * sqrt(rate))^2)
//   accel = R_world_body^T (a_world - g_world) + b_a + n_a
//   b[k] = b[k-1] + sigma_bg * sqrt(dt) * N(0, 1)   (dt: time since the previous sample)
// with g_world = (0, 0, -gravity). At rest and level the accelerometer reads +gravity on z.
#pragma once

#include <string>

#include "thicket/core/random.h"
#include "thicket/core/sensor_data.h"
#include "thicket/sim/vehicle_state.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

// Defaults are the ADIS16448 example of the Kalibr wiki.
struct ImuOptions {
  double rate_hz = 500.0;                             // sample rate (sets the white-noise sigma)
  double gyro_noise_density_rad_s_sqrt_hz = 1.87e-4;  // gyro white noise, rad/s/sqrt(Hz)
  double gyro_bias_random_walk_rad_s2_sqrt_hz = 2.66e-5;  // gyro bias walk, rad/s^2/sqrt(Hz)
  double accel_noise_density_m_s2_sqrt_hz = 1.86e-3;      // accel white noise, m/s^2/sqrt(Hz)
  double accel_bias_random_walk_m_s3_sqrt_hz = 4.33e-4;   // accel bias walk, m/s^3/sqrt(Hz)
  double gyro_initial_bias_sigma_rad_s = 0.005;           // std dev of each gyro bias at start
  double accel_initial_bias_sigma_m_s2 = 0.05;            // std dev of each accel bias at start
  double gravity_m_s2 = 9.81;                             // magnitude of gravity (along world -z)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, ImuOptions& opts);

class Imu {
 public:
  // Draws the initial biases from `rng`.
  Imu(const ImuOptions& opts, core::Rng& rng);

  // One sample of the true motion at time t_s: walks the biases by the time since the last
  // sample (none on the first), then adds biases and white noise.
  core::ImuSample measure(core::Seconds t_s, const core::Pose& T_world_body,
                          const core::Vec3& omega_body_rad_s, const core::Vec3& a_world_m_s2,
                          core::Rng& rng);
  core::ImuSample measure(const VehicleState& state, core::Rng& rng);

  // Discrete white-noise std devs per sample: density * sqrt(rate_hz).
  double gyro_sigma_rad_s() const;
  double accel_sigma_m_s2() const;
  double period_s() const { return 1.0 / opts_.rate_hz; }

  // Current true biases (for evaluation; a real IMU does not tell).
  const core::Vec3& gyro_bias_rad_s() const { return b_gyro_; }
  const core::Vec3& accel_bias_m_s2() const { return b_accel_; }
  const ImuOptions& options() const { return opts_; }

 private:
  const ImuOptions opts_;
  core::Vec3 b_gyro_ = core::Vec3::Zero();
  core::Vec3 b_accel_ = core::Vec3::Zero();
  core::Seconds last_t_s_ = 0;
  bool has_last_ = false;
};

}  // namespace thicket::sim
