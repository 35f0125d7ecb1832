// The high-level command both vehicles take (and an autopilot would, on hardware).
#pragma once

#include "thicket/core/geometry.h"

namespace thicket::core {

struct MotionCommand {
  enum class Mode { kVelocity, kAcceleration };
  Mode mode = Mode::kVelocity;
  // Set-point in the yaw-aligned body frame (x forward, y left, z up; roll and pitch
  // removed): m/s in kVelocity mode, m/s^2 in kAcceleration mode.
  Vec3 setpoint = Vec3::Zero();
  double yaw_rate_rad_s = 0;  // about world z
};

}  // namespace thicket::core
