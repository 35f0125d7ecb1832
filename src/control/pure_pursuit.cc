#include "thicket/control/pure_pursuit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "thicket/core/config.h"

namespace thicket::control {

namespace {

double wrap(double a) {
  a = std::remainder(a, 2.0 * core::kPi);
  return a <= -core::kPi ? a + 2.0 * core::kPi : a;
}

}  // namespace

const core::EnumNames<OnBlocked>& enum_names(OnBlocked) {
  static const core::EnumNames<OnBlocked> names{{"hover", OnBlocked::kHover},
                                                {"turn_in_place", OnBlocked::kTurnInPlace}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, PurePursuitOptions& o) {
  s.add(p + ".lookahead_m", &o.lookahead_m, "m",
        "waypoint distance along the path ahead of the closest point (larger: smoother)")
      .min(0, true);
  s.add(p + ".kp_1_s", &o.kp_1_s, "1/s", "proportional gain: velocity per m of waypoint error")
      .min(0, true);
  s.add(p + ".kd_s", &o.kd_s, "s", "derivative gain on the waypoint error").min(0);
  s.add(p + ".max_speed_m_s", &o.max_speed_m_s, "m/s", "bound of the horizontal velocity set-point")
      .min(0.05)
      .max(30);
  s.add(p + ".max_climb_rate_m_s", &o.max_climb_rate_m_s, "m/s",
        "bound of the vertical velocity set-point")
      .min(0);
  s.add(p + ".yaw_kp_1_s", &o.yaw_kp_1_s, "1/s", "yaw rate per rad of heading error").min(0);
  s.add(p + ".max_yaw_rate_rad_s", &o.max_yaw_rate_rad_s, "rad/s", "bound of the yaw rate").min(0);
  s.add_enum(p + ".on_blocked", &o.on_blocked,
             "when every trajectory is in collision: hover (stop) or turn_in_place");
  s.add(p + ".turn_in_place_rate_rad_s", &o.turn_in_place_rate_rad_s, "rad/s",
        "yaw rate of turn_in_place")
      .min(0);
}

PurePursuit::PurePursuit(const PurePursuitOptions& opts) : opts_(opts) {
  core::validate(opts_, "control.pursuit");
}

void PurePursuit::set_path(std::vector<core::Vec3> path_local) {
  path_ = std::move(path_local);
  if (path_.size() < 2) path_.clear();
  s_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    s_[i] = s_[i - 1] + (path_[i] - path_[i - 1]).norm();
  segment_ = 0;
  blocked_ = false;
  have_prev_ = false;
  tracking_ = {};
}

void PurePursuit::set_blocked(int turn_direction) {
  blocked_ = true;
  turn_direction_ = turn_direction >= 0 ? 1 : -1;
  have_prev_ = false;
}

void PurePursuit::clear() { set_path({}); }

std::pair<double, double> PurePursuit::closest_point(const std::vector<core::Vec3>& path,
                                                     const std::vector<double>& s,
                                                     const core::Vec3& p, std::size_t first_segment,
                                                     std::size_t* segment) {
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = 0;
  std::size_t best_i = first_segment;
  for (std::size_t i = first_segment; i + 1 < path.size(); ++i) {
    const core::Vec3 a = path[i], ab = path[i + 1] - a;
    const double len2 = ab.squaredNorm();
    const double f = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (a + f * ab - p).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best_s = s[i] + f * (s[i + 1] - s[i]), best_i = i;
  }
  if (segment) *segment = best_i;
  return {best_s, std::sqrt(best_d2)};
}

core::Vec3 PurePursuit::point_at(double s_m) const {
  if (s_m <= 0) return path_.front();
  if (s_m >= s_.back()) return path_.back();
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s_m) - s_.begin()) - 1;
  const double span = s_[i + 1] - s_[i];
  const double f = span > 0 ? (s_m - s_[i]) / span : 0.0;
  return path_[i] + f * (path_[i + 1] - path_[i]);
}

core::MotionCommand PurePursuit::command(const core::Pose& T_local_body, double t_s) {
  core::MotionCommand cmd;  // velocity mode, zero: hover
  if (blocked_) {
    if (opts_.on_blocked == OnBlocked::kTurnInPlace) {
      cmd.yaw_rate_rad_s =
          turn_direction_ * std::min(opts_.turn_in_place_rate_rad_s, opts_.max_yaw_rate_rad_s);
    }
    return cmd;
  }
  if (!has_path()) return cmd;

  const core::Vec3 p = T_local_body.translation();
  const core::Vec3 x_body = T_local_body.linear().col(0);
  const double yaw = std::atan2(x_body.y(), x_body.x());
  const auto [s_closest, distance] = closest_point(path_, s_, p, segment_, &segment_);
  const double length = s_.back();
  tracking_.closest_s_m = s_closest;
  tracking_.cross_track_m = distance;
  tracking_.at_end = s_closest >= length - 1e-9;
  tracking_.waypoint = point_at(std::min(length, s_closest + opts_.lookahead_m));

  const core::Vec3 e = tracking_.waypoint - p;
  core::Vec3 v = opts_.kp_1_s * e;
  if (have_prev_ && t_s > prev_t_s_) v += opts_.kd_s * (e - prev_error_) / (t_s - prev_t_s_);
  have_prev_ = true;
  prev_error_ = e;
  prev_t_s_ = t_s;
  const double horizontal = v.head<2>().norm();
  if (horizontal > opts_.max_speed_m_s) v.head<2>() *= opts_.max_speed_m_s / horizontal;
  v.z() = std::clamp(v.z(), -opts_.max_climb_rate_m_s, opts_.max_climb_rate_m_s);

  // Into the yaw-aligned body frame.
  const double c = std::cos(yaw), sn = std::sin(yaw);
  cmd.setpoint = core::Vec3(c * v.x() + sn * v.y(), -sn * v.x() + c * v.y(), v.z());
  if (e.head<2>().norm() > 1e-3) {
    const double bearing = std::atan2(e.y(), e.x());
    cmd.yaw_rate_rad_s = std::clamp(opts_.yaw_kp_1_s * wrap(bearing - yaw),
                                    -opts_.max_yaw_rate_rad_s, opts_.max_yaw_rate_rad_s);
  }
  return cmd;
}

}  // namespace thicket::control
