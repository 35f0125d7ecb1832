// A four-wheel skid-steer rover on the ground (the paper's second vehicle), after the
// kinematics of Mandow et al., "Experimental kinematics for wheeled skid-steer mobile robots",
// IROS 2007: the left and right wheel pairs turn at surface speeds v_l, v_r and
//   v = (1 - s) (v_l + v_r) / 2,    omega = (1 - s) (v_r - v_l) / (chi B)
// with track width B, longitudinal slip fraction s and ICR expansion factor chi >= 1 (chi = 1:
// ideal differential drive). The drive controller knows neither s nor chi: it sets
//   v_l = v_c - omega_c B / 2,  v_r = v_c + omega_c B / 2
// from the command, so with slip the wheels (and encoders) turn more than the body moves.
// Commands: only setpoint.x (forward speed, or forward acceleration integrated into a speed
// target in acceleration mode) and yaw_rate_rad_s are used; setpoint y and z are ignored.
// Wheel speeds follow their targets with a first-order lag. Poses integrate along exact arcs
// in the ground plane (speed along the slope); sideways slip is a random displacement with
// std dev lateral_slip_m_per_sqrt_m * sqrt(distance). The body origin stays body_height_m
// above the ground, its z axis along the ground normal (or vertical).
#pragma once

#include <string>

#include "thicket/core/command.h"
#include "thicket/core/random.h"
#include "thicket/sim/encoders.h"
#include "thicket/sim/vehicle_state.h"
#include "thicket/world/ground.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct RoverOptions {
  double track_width_m = 0.5;              // distance between left and right wheel centres
  double wheel_radius_m = 0.1;             // wheel radius
  double body_height_m = 0.15;             // body origin above the ground (vertically)
  double max_speed_m_s = 1.0;              // forward speed commands are clamped to this
  double max_yaw_rate_rad_s = 1.0;         // yaw rate commands are clamped to this
  double speed_tau_s = 0.2;                // time constant of the wheel speeds
  double longitudinal_slip = 0.0;          // fraction of wheel surface speed lost to slip
  double track_expansion = 1.0;            // ICR expansion factor chi (effective / real track)
  double lateral_slip_m_per_sqrt_m = 0.0;  // sideways slip std dev per sqrt(m) travelled
  bool follow_ground_normal = true;        // roll and pitch from the ground normal (else level)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, RoverOptions& opts);

class Rover {
 public:
  // Starts at rest at the x, y and yaw of T_world_body, placed on `ground` (which must
  // outlive the rover); the wheel angles start at zero.
  Rover(const RoverOptions& opts, const world::Ground& ground,
        const core::Pose& T_world_body = core::Pose::Identity());

  // Advances dt_s under the command held constant; lateral slip draws from `rng` (nothing is
  // drawn when lateral_slip_m_per_sqrt_m is 0).
  void step(const core::MotionCommand& cmd, double dt_s, core::Rng& rng);

  const VehicleState& state() const { return state_; }
  // Cumulative wheel angles, front left, front right, rear left, rear right (for encoders).
  const WheelAngles& wheel_angles_rad() const { return wheel_angles_rad_; }
  double left_wheel_speed_m_s() const { return v_left_m_s_; }  // surface speed
  double right_wheel_speed_m_s() const { return v_right_m_s_; }
  double heading_rad() const { return heading_rad_; }
  const RoverOptions& options() const { return opts_; }

 private:
  core::Pose pose_on_ground(double x, double y, double heading_rad) const;

  const RoverOptions opts_;
  const world::Ground* ground_;
  VehicleState state_;
  double heading_rad_ = 0;
  double speed_target_m_s_ = 0;  // acceleration mode integrates into this
  double v_left_m_s_ = 0, v_right_m_s_ = 0;
  WheelAngles wheel_angles_rad_{0, 0, 0, 0};
};

}  // namespace thicket::sim
