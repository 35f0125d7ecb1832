#include "thicket/core/geometry.h"

namespace thicket::core {

Mat3 rotation_from_ypr(double yaw_rad, double pitch_rad, double roll_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Vec3::UnitX()))
      .toRotationMatrix();
}

Pose pose_from_xyz_ypr(const Vec3& p, double yaw_rad, double pitch_rad, double roll_rad) {
  Pose T = Pose::Identity();
  T.linear() = rotation_from_ypr(yaw_rad, pitch_rad, roll_rad);
  T.translation() = p;
  return T;
}

}  // namespace thicket::core
