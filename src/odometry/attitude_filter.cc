#include "thicket/odometry/attitude_filter.h"

#include <cmath>

#include "thicket/core/config.h"

namespace thicket::odometry {

using core::Mat3;
using core::Vec3;

void describe(core::ConfigSchema& s, const std::string& p, AttitudeFilterOptions& o) {
  s.add(p + ".gravity_gain_1_s", &o.gravity_gain_1_s, "1/s",
        "rate at which roll and pitch follow the accelerometer (0: gyro only)")
      .min(0)
      .max(10);
  s.add(p + ".max_accel_error_m_s2", &o.max_accel_error_m_s2, "m/s^2",
        "the accelerometer is ignored when |a| is farther than this from gravity")
      .min(0);
  s.add(p + ".gravity_m_s2", &o.gravity_m_s2, "m/s^2", "magnitude of gravity").min(0, true);
}

Mat3 rotation_exp(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

namespace {

Eigen::Quaterniond quat_exp(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-12)
    return Eigen::Quaterniond(1, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle));
}

}  // namespace

AttitudeFilter::AttitudeFilter(const AttitudeFilterOptions& opts) : opts_(opts) {
  core::validate(opts_, "odometry.flow.attitude");
}

void AttitudeFilter::add(const core::ImuSample& sample) {
  const Vec3& a = sample.accel_m_s2;
  const Vec3 gyro = sample.gyro_rad_s - gyro_bias_rad_s_;
  if (!has_sample_) {
    has_sample_ = true;
    t_last_s_ = sample.t_s;
    gyro_last_ = gyro;
    if (a.norm() > 1e-6) {
      // The accelerometer reads +g along the body's up direction when at rest.
      Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(a.normalized(), Vec3::UnitZ());
      const Mat3 R = q.toRotationMatrix();
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      q_odom_body_ = Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Vec3::UnitZ())) * q;
      q_odom_body_.normalize();
    }
    return;
  }
  const double dt = sample.t_s - t_last_s_;
  if (dt > 0) {
    const Vec3 w = 0.5 * (gyro_last_ + gyro);
    Vec3 correction = Vec3::Zero();
    const double an = a.norm();
    if (opts_.gravity_gain_1_s > 0 && an > 1e-6 &&
        std::abs(an - opts_.gravity_m_s2) <= opts_.max_accel_error_m_s2) {
      const Vec3 up_est = q_odom_body_.conjugate() * Vec3::UnitZ();
      correction = opts_.gravity_gain_1_s * (a / an).cross(up_est);
    }
    q_odom_body_ = (q_odom_body_ * quat_exp((w + correction) * dt)).normalized();
    q_gyro_ = (q_gyro_ * quat_exp(w * dt)).normalized();
    t_last_s_ = sample.t_s;
  }
  gyro_last_ = gyro;
}

Mat3 AttitudeFilter::R_odom_body(core::Seconds t_s) const {
  if (!has_sample_) return Mat3::Identity();
  return (q_odom_body_ * quat_exp(gyro_last_ * (t_s - t_last_s_))).toRotationMatrix();
}

Mat3 AttitudeFilter::gyro_rotation(core::Seconds t_s) const {
  if (!has_sample_) return Mat3::Identity();
  return (q_gyro_ * quat_exp(gyro_last_ * (t_s - t_last_s_))).toRotationMatrix();
}

}  // namespace thicket::odometry
