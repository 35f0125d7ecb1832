#include "thicket/sim/rover.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/config.h"
#include "thicket/sim/attitude.h"

namespace thicket::sim {

using core::Vec3;

void describe(core::ConfigSchema& s, const std::string& p, RoverOptions& o) {
  s.add(p + ".track_width_m", &o.track_width_m, "m", "distance between left and right wheels")
      .min(0, true);
  s.add(p + ".wheel_radius_m", &o.wheel_radius_m, "m", "wheel radius").min(0, true);
  s.add(p + ".body_height_m", &o.body_height_m, "m", "body origin above the ground").min(0);
  s.add(p + ".max_speed_m_s", &o.max_speed_m_s, "m/s", "forward speed limit").min(0, true);
  s.add(p + ".max_yaw_rate_rad_s", &o.max_yaw_rate_rad_s, "rad/s", "yaw rate limit").min(0, true);
  s.add(p + ".speed_tau_s", &o.speed_tau_s, "s", "time constant of the wheel speeds").min(0);
  s.add(p + ".longitudinal_slip", &o.longitudinal_slip, "",
        "fraction of wheel surface speed lost to slip")
      .min(0)
      .max(1, true);
  s.add(p + ".track_expansion", &o.track_expansion, "",
        "ICR expansion factor: effective over real track width (1: no skid)")
      .min(1)
      .max(5);
  s.add(p + ".lateral_slip_m_per_sqrt_m", &o.lateral_slip_m_per_sqrt_m, "m/sqrt(m)",
        "std dev of sideways slip per sqrt of distance travelled")
      .min(0);
  s.add(p + ".follow_ground_normal", &o.follow_ground_normal, "",
        "roll and pitch follow the ground normal (false: stay level)");
}

Rover::Rover(const RoverOptions& opts, const world::Ground& ground, const core::Pose& T_world_body)
    : opts_(opts), ground_(&ground) {
  const core::Mat3 R = T_world_body.linear();
  heading_rad_ = std::atan2(R(1, 0), R(0, 0));
  const Vec3 p = T_world_body.translation();
  state_.T_world_body = pose_on_ground(p.x(), p.y(), heading_rad_);
}

core::Pose Rover::pose_on_ground(double x, double y, double heading_rad) const {
  core::Pose T = core::Pose::Identity();
  const Vec3 up = opts_.follow_ground_normal ? ground_->normal(x, y) : Vec3::UnitZ();
  T.linear() = rotation_from_z_and_heading(up, heading_rad);
  T.translation() = Vec3(x, y, ground_->height(x, y) + opts_.body_height_m);
  return T;
}

void Rover::step(const core::MotionCommand& cmd, double dt_s, core::Rng& rng) {
  if (dt_s <= 0) return;
  const double v_max = opts_.max_speed_m_s;
  if (cmd.mode == core::MotionCommand::Mode::kVelocity) {
    speed_target_m_s_ = std::clamp(cmd.setpoint.x(), -v_max, v_max);
  } else {
    speed_target_m_s_ = std::clamp(speed_target_m_s_ + cmd.setpoint.x() * dt_s, -v_max, v_max);
  }
  const double yaw_rate =
      std::clamp(cmd.yaw_rate_rad_s, -opts_.max_yaw_rate_rad_s, opts_.max_yaw_rate_rad_s);

  // Drive controller (nominal geometry) and wheel-speed lag.
  const double half_b = 0.5 * opts_.track_width_m;
  const double target_l = speed_target_m_s_ - yaw_rate * half_b;
  const double target_r = speed_target_m_s_ + yaw_rate * half_b;
  const double alpha = opts_.speed_tau_s > 0 ? 1.0 - std::exp(-dt_s / opts_.speed_tau_s) : 1.0;
  v_left_m_s_ += alpha * (target_l - v_left_m_s_);
  v_right_m_s_ += alpha * (target_r - v_right_m_s_);
  const double dl = v_left_m_s_ / opts_.wheel_radius_m * dt_s;
  const double dr = v_right_m_s_ / opts_.wheel_radius_m * dt_s;
  wheel_angles_rad_[0] += dl;
  wheel_angles_rad_[2] += dl;
  wheel_angles_rad_[1] += dr;
  wheel_angles_rad_[3] += dr;

  // Body motion with slip (Mandow et al. 2007).
  const double keep = 1.0 - opts_.longitudinal_slip;
  double v = keep * 0.5 * (v_left_m_s_ + v_right_m_s_);
  const double omega =
      keep * (v_right_m_s_ - v_left_m_s_) / (opts_.track_expansion * opts_.track_width_m);

  const Vec3 p0 = state_.T_world_body.translation();
  const core::Mat3 R0 = state_.T_world_body.linear();
  const Vec3 v0 = state_.v_world_m_s;
  // Speed is along the slope: the ground-plane step is shortened by the slope along the heading.
  const Vec3 n = ground_->normal(p0.x(), p0.y());
  const double c = std::cos(heading_rad_), s = std::sin(heading_rad_);
  const double slope = -(n.x() * c + n.y() * s) / n.z();
  v /= std::sqrt(1 + slope * slope);

  const double psi0 = heading_rad_, dpsi = omega * dt_s;
  double dx, dy;
  if (std::abs(dpsi) > 1e-9) {
    const double r = v / omega;
    dx = r * (std::sin(psi0 + dpsi) - std::sin(psi0));
    dy = -r * (std::cos(psi0 + dpsi) - std::cos(psi0));
  } else {
    dx = v * dt_s * std::cos(psi0 + 0.5 * dpsi);
    dy = v * dt_s * std::sin(psi0 + 0.5 * dpsi);
  }
  heading_rad_ = wrap_angle(psi0 + dpsi);
  if (opts_.lateral_slip_m_per_sqrt_m > 0) {
    const double dist = std::abs(v) * dt_s;
    const double side = std::normal_distribution<double>(0.0, 1.0)(rng) *
                        opts_.lateral_slip_m_per_sqrt_m * std::sqrt(dist);
    dx -= side * std::sin(heading_rad_);
    dy += side * std::cos(heading_rad_);
  }

  state_.T_world_body = pose_on_ground(p0.x() + dx, p0.y() + dy, heading_rad_);
  state_.v_world_m_s = (state_.T_world_body.translation() - p0) / dt_s;
  state_.a_world_m_s2 = (state_.v_world_m_s - v0) / dt_s;
  state_.omega_body_rad_s = rotation_log(R0.transpose() * state_.T_world_body.linear()) / dt_s;
  state_.t_s += dt_s;
}

}  // namespace thicket::sim
