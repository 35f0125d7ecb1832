// Attitude of the body in the odometry frame from the gyro, with the accelerometer's gravity
// direction pulling roll and pitch back at a small gain (a complementary filter, Mahony,
// Hamel and Pflimlin, "Nonlinear complementary filters on the special orthogonal group",
// IEEE TAC 2008, without the bias estimate). The odometry frame is gravity-aligned (z up)
// with its x axis along the body's heading at the first sample. Beside the filtered attitude
// the pure integral of the gyro is kept: the rotation between two camera frames comes from it.
#pragma once

#include <string>

#include "thicket/core/geometry.h"
#include "thicket/core/sensor_data.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::odometry {

struct AttitudeFilterOptions {
  double gravity_gain_1_s = 0.3;      // rate at which roll and pitch follow the accelerometer
  double max_accel_error_m_s2 = 2.0;  // accelerometer ignored when |a| is this far from g
  double gravity_m_s2 = 9.81;         // magnitude of gravity
};

void describe(core::ConfigSchema& schema, const std::string& prefix, AttitudeFilterOptions& opts);

// SO(3) exponential of a rotation vector (axis * angle).
core::Mat3 rotation_exp(const core::Vec3& rotation_vector);

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeFilterOptions& opts = {});

  // Samples in time order. The first sets roll and pitch from its accelerometer (yaw 0);
  // each later one integrates the mean of its rate and the previous one over the gap.
  void add(const core::ImuSample& sample);

  // The gyro bias subtracted from every later sample (e.g. the mean rate at rest).
  void set_gyro_bias(const core::Vec3& bias_rad_s) { gyro_bias_rad_s_ = bias_rad_s; }
  const core::Vec3& gyro_bias_rad_s() const { return gyro_bias_rad_s_; }

  bool initialised() const { return has_sample_; }
  // Filtered attitude at t_s, extrapolated from the last sample with its rate (identity
  // before any sample).
  core::Mat3 R_odom_body(core::Seconds t_s) const;
  // Pure integral of the gyro at t_s (same extrapolation); only differences of it mean
  // anything: gyro_rotation(t0)^T gyro_rotation(t1) is the body rotation from t0 to t1.
  core::Mat3 gyro_rotation(core::Seconds t_s) const;

 private:
  const AttitudeFilterOptions opts_;
  bool has_sample_ = false;
  core::Seconds t_last_s_ = 0;
  core::Vec3 gyro_last_ = core::Vec3::Zero();  // bias removed
  core::Vec3 gyro_bias_rad_s_ = core::Vec3::Zero();
  Eigen::Quaterniond q_odom_body_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_gyro_ = Eigen::Quaterniond::Identity();
};

}  // namespace thicket::odometry
