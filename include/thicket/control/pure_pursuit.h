// Pure pursuit path tracking (Coulter, "Implementation of the pure pursuit path tracking
// algorithm", CMU-RI-TR-92-01, 1992) with a PD law toward the waypoint, as in Dey, Shankar,
// Zeng et al., "Vision and Learning for Deliberative Monocular Cluttered Flight", sec.
// "Planning and Control": find the closest point of the path to the vehicle, put the waypoint
// lookahead_m further along the path (clamped at its end), and head toward it.
//
// With e the waypoint minus the vehicle position (local frame), the velocity set-point is
//   v = kp e + kd de/dt   (de/dt by finite difference between calls on the same path),
// scaled down as a whole so that its horizontal norm is at most max_speed_m_s, its vertical part
// clamped to max_climb_rate_m_s; it is given in the yaw-aligned body frame. On the path the
// waypoint stays lookahead_m ahead, so with kp * lookahead_m > max_speed_m_s the vehicle cruises
// at max_speed_m_s and slows only near the path's end. The yaw rate turns the heading toward the
// waypoint: yaw_rate = yaw_kp (bearing of e - yaw), clamped to max_yaw_rate_rad_s.
//
// The path is replaced at every replan (set_path). When the planner finds every trajectory in
// collision the caller calls set_blocked(): the command then stops and hovers, or turns in place
// (on_blocked), until the next set_path. With no path the command is to hover.
#pragma once

#include <string>
#include <vector>

#include "thicket/core/command.h"
#include "thicket/core/enum_names.h"
#include "thicket/core/geometry.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::control {

// What to command when every trajectory is in collision (names: hover, turn_in_place).
enum class OnBlocked { kHover, kTurnInPlace };
const core::EnumNames<OnBlocked>& enum_names(OnBlocked);

struct PurePursuitOptions {
  double lookahead_m = 1.0;                        // waypoint distance ahead of the closest point
  double kp_1_s = 2.5;                             // proportional gain on the waypoint error
  double kd_s = 0.1;                               // derivative gain on the waypoint error
  double max_speed_m_s = 2.0;                      // bound of the horizontal velocity set-point
  double max_climb_rate_m_s = 1.0;                 // bound of the vertical velocity set-point
  double yaw_kp_1_s = 2.0;                         // yaw rate per rad of heading error
  double max_yaw_rate_rad_s = 1.5;                 // bound of the commanded yaw rate
  OnBlocked on_blocked = OnBlocked::kTurnInPlace;  // all in collision: hover or turn_in_place
  double turn_in_place_rate_rad_s = 0.8;           // yaw rate of turn_in_place
};

void describe(core::ConfigSchema& schema, const std::string& prefix, PurePursuitOptions& opts);

// Where the vehicle is relative to the path, after the last command().
struct Tracking {
  double closest_s_m = 0;                    // arc length of the closest point
  double cross_track_m = 0;                  // distance from the vehicle to it
  core::Vec3 waypoint = core::Vec3::Zero();  // local frame
  bool at_end = false;                       // the closest point is the path's end
};

class PurePursuit {
 public:
  explicit PurePursuit(const PurePursuitOptions& opts = {});

  // Replaces the path (points in the local frame, e.g. planning::PlanResult::path_local) and
  // clears the blocked state; fewer than two points leave no path.
  void set_path(std::vector<core::Vec3> path_local);
  // No safe trajectory: stop and hover or turn in place (turn_direction: +1 left, -1 right).
  void set_blocked(int turn_direction = 1);
  void clear();

  // The command for the body pose T_local_body at time t_s.
  core::MotionCommand command(const core::Pose& T_local_body, double t_s);

  bool blocked() const { return blocked_; }
  bool has_path() const { return path_.size() >= 2; }
  const std::vector<core::Vec3>& path() const { return path_; }
  const Tracking& tracking() const { return tracking_; }
  const PurePursuitOptions& options() const { return opts_; }

  // The closest point of `path` to p as (arc length, distance), searching segments from
  // `first_segment` on.
  static std::pair<double, double> closest_point(const std::vector<core::Vec3>& path,
                                                 const std::vector<double>& s, const core::Vec3& p,
                                                 std::size_t first_segment, std::size_t* segment);

 private:
  core::Vec3 point_at(double s_m) const;

  const PurePursuitOptions opts_;
  std::vector<core::Vec3> path_;
  std::vector<double> s_;  // cumulative arc length
  std::size_t segment_ = 0;
  bool blocked_ = false;
  int turn_direction_ = 1;
  bool have_prev_ = false;
  core::Vec3 prev_error_ = core::Vec3::Zero();
  double prev_t_s_ = 0;
  Tracking tracking_;
};

}  // namespace thicket::control
