#include "thicket/sim/attitude.h"

#include <algorithm>
#include <cmath>

namespace thicket::sim {

core::Mat3 rotation_from_z_and_heading(const core::Vec3& z_world, double heading_rad) {
  const core::Vec3 z_b = z_world.normalized();
  const core::Vec3 x_c(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const core::Vec3 y_b = z_b.cross(x_c).normalized();
  const core::Vec3 x_b = y_b.cross(z_b);
  core::Mat3 R;
  R.col(0) = x_b;
  R.col(1) = y_b;
  R.col(2) = z_b;
  return R;
}

core::Vec3 rotation_log(const core::Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

double tilt_rad(const core::Mat3& R_world_body) {
  return std::acos(std::clamp(R_world_body(2, 2), -1.0, 1.0));
}

double wrap_angle(double angle_rad) {
  double a = std::remainder(angle_rad, 2 * core::kPi);
  if (a <= -core::kPi) a += 2 * core::kPi;
  return a;
}

}  // namespace thicket::sim
