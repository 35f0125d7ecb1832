// Attitude from a thrust (or ground-normal) axis and a heading, as the desired rotation of
// Mellinger and Kumar, "Minimum snap trajectory generation and control for quadrotors",
// ICRA 2011, Sec. IV: z_b = given axis, x_c = (cos yaw, sin yaw, 0),
// y_b = (z_b x x_c) / |z_b x x_c|, x_b = y_b x z_b. A forward-tilted axis gives a nose-down body.
#pragma once

#include "thicket/core/geometry.h"

namespace thicket::sim {

// R_world_body with body z along `z_world` (need not be unit; must not be horizontal along the
// heading) and body x in the vertical plane through the heading.
core::Mat3 rotation_from_z_and_heading(const core::Vec3& z_world, double heading_rad);

// Rotation vector (axis * angle) of R, with the angle in [0, pi].
core::Vec3 rotation_log(const core::Mat3& R);

// Angle between the body z axis and world z (0 when level).
double tilt_rad(const core::Mat3& R_world_body);

// angle wrapped to (-pi, pi].
double wrap_angle(double angle_rad);

}  // namespace thicket::sim
