// Wheel odometry of the skid-steer rover (Dey, Shankar, Zeng et al., sec. "Rover": four motors
// with integrated encoders at 1633 counts per revolution). The kinematics of Mandow et al.,
// "Experimental kinematics for wheeled skid-steer mobile robots", IROS 2007: with the left and
// right wheel pairs' surface distances d_l, d_r (each the mean of its front and rear wheel)
//   ds = (1 - s) (d_l + d_r) / 2,    dtheta = (1 - s) (d_r - d_l) / (chi B)
// for the track width B, a longitudinal slip fraction s and the ICR expansion factor chi
// (1: ideal differential drive), integrated along exact arcs in the ground plane.
#pragma once

#include <optional>
#include <string>

#include "thicket/core/geometry.h"
#include "thicket/core/sensor_data.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::odometry {

struct WheelOdometryOptions {
  int counts_per_rev = 1633;       // encoder counts per wheel revolution
  double wheel_radius_m = 0.1;     // wheel radius
  double track_width_m = 0.5;      // distance between left and right wheel centres
  double track_expansion = 1.0;    // ICR expansion factor chi (effective / real track)
  double longitudinal_slip = 0.0;  // fraction of wheel surface distance lost to slip
};

void describe(core::ConfigSchema& schema, const std::string& prefix, WheelOdometryOptions& opts);

struct WheelUpdate {
  core::Seconds t_s = 0;
  double x_m = 0, y_m = 0;         // position in the odometry frame (start: origin, x forward)
  double heading_rad = 0;          // heading, unwrapped (the integral of the turns)
  double v_m_s = 0;                // forward speed over the last interval
  double yaw_rate_rad_s = 0;       // turn rate over the last interval
  core::Pose T_odom_body() const;  // planar pose (z 0)
};

class WheelOdometry {
 public:
  explicit WheelOdometry(const WheelOdometryOptions& opts = {});

  // Cumulative counts in time order (front left, front right, rear left, rear right). The
  // first reading is the zero; each later one moves the pose. Throws core::InputError for a
  // time not after the previous reading's.
  WheelUpdate add(const core::EncoderReading& reading);

  const WheelUpdate& state() const { return state_; }
  double distance_per_count_m() const;
  const WheelOdometryOptions& options() const { return opts_; }

 private:
  const WheelOdometryOptions opts_;
  std::optional<core::EncoderReading> last_;
  WheelUpdate state_;
};

}  // namespace thicket::odometry
