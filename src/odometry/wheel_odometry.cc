#include "thicket/odometry/wheel_odometry.h"

#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::odometry {

void describe(core::ConfigSchema& s, const std::string& p, WheelOdometryOptions& o) {
  s.add(p + ".counts_per_rev", &o.counts_per_rev, "counts", "encoder counts per wheel revolution")
      .min(1);
  s.add(p + ".wheel_radius_m", &o.wheel_radius_m, "m", "wheel radius").min(0, true);
  s.add(p + ".track_width_m", &o.track_width_m, "m", "distance between left and right wheels")
      .min(0, true);
  s.add(p + ".track_expansion", &o.track_expansion, "",
        "ICR expansion factor chi of skid steering (effective track / real track; 1: ideal)")
      .min(1);
  s.add(p + ".longitudinal_slip", &o.longitudinal_slip, "",
        "fraction of the wheels' surface distance lost to slip")
      .min(0)
      .max(1, true);
}

core::Pose WheelUpdate::T_odom_body() const {
  return core::pose_from_xyz_ypr({x_m, y_m, 0}, heading_rad, 0, 0);
}

WheelOdometry::WheelOdometry(const WheelOdometryOptions& opts) : opts_(opts) {
  core::validate(opts_, "odometry.wheel");
}

double WheelOdometry::distance_per_count_m() const {
  return 2 * core::kPi * opts_.wheel_radius_m / opts_.counts_per_rev;
}

WheelUpdate WheelOdometry::add(const core::EncoderReading& r) {
  if (!last_) {
    last_ = r;
    state_.t_s = r.t_s;
    return state_;
  }
  const double dt = r.t_s - last_->t_s;
  if (!(dt > 0)) {
    throw core::InputError("wheel odometry: reading time " + std::to_string(r.t_s) +
                           " s is not after the previous one's " + std::to_string(last_->t_s) +
                           " s");
  }
  const double k = distance_per_count_m();
  auto delta = [&](int i) { return static_cast<double>(r.counts[i] - last_->counts[i]) * k; };
  const double d_left = 0.5 * (delta(0) + delta(2));
  const double d_right = 0.5 * (delta(1) + delta(3));
  const double keep = 1.0 - opts_.longitudinal_slip;
  const double ds = keep * 0.5 * (d_left + d_right);
  const double dtheta = keep * (d_right - d_left) / (opts_.track_expansion * opts_.track_width_m);
  // Exact arc: chord length 2 sin(dtheta / 2) / dtheta * ds along the mean heading.
  const double chord = std::abs(dtheta) < 1e-9 ? ds : ds * 2 * std::sin(0.5 * dtheta) / dtheta;
  const double mid = state_.heading_rad + 0.5 * dtheta;
  state_.x_m += chord * std::cos(mid);
  state_.y_m += chord * std::sin(mid);
  state_.heading_rad += dtheta;
  state_.v_m_s = ds / dt;
  state_.yaw_rate_rad_s = dtheta / dt;
  state_.t_s = r.t_s;
  last_ = r;
  return state_;
}

}  // namespace thicket::odometry
