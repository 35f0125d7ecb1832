// Geometry types and frame conventions (docs/frames.md).
// World: x forward (goal direction at start), y left, z up. Camera: OpenCV (x right, y down,
// z forward). T_a_b maps coordinates in frame b into frame a.
#pragma once

#include <Eigen/Geometry>

namespace thicket::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Pose = Eigen::Isometry3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// R = Rz(yaw) * Ry(pitch) * Rx(roll), right-handed about z up, y left, x forward:
// positive yaw turns left, positive pitch tilts the nose down, positive roll lowers the left side.
Mat3 rotation_from_ypr(double yaw_rad, double pitch_rad, double roll_rad);

// A pose from a position and yaw, pitch, roll (as rotation_from_ypr).
Pose pose_from_xyz_ypr(const Vec3& p, double yaw_rad, double pitch_rad, double roll_rad);

// A ray with unit direction.
struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
  Vec3 at(double t) const { return origin + t * direction; }
};

}  // namespace thicket::core
