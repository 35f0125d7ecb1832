#include "thicket/core/camera.h"

#include <cmath>

#include "thicket/core/config.h"

namespace thicket::core {

void describe(ConfigSchema& s, const std::string& p, CameraOptions& o) {
  s.add(p + ".width_px", &o.width_px, "px", "image width").min(8).max(8192);
  s.add(p + ".height_px", &o.height_px, "px", "image height").min(8).max(8192);
  s.add(p + ".hfov_deg", &o.hfov_deg, "deg", "horizontal field of view").min(1).max(170);
  s.add(p + ".mount_xyz_m", &o.mount_xyz_m, "m", "camera centre in the body frame (x, y, z)")
      .size(3);
  s.add(p + ".mount_yaw_deg", &o.mount_yaw_deg, "deg", "optical axis yaw from body forward");
  s.add(p + ".mount_pitch_deg", &o.mount_pitch_deg, "deg",
        "optical axis pitch, positive down (90 looks straight down)")
      .min(-90)
      .max(90);
  s.add(p + ".mount_roll_deg", &o.mount_roll_deg, "deg", "roll about the optical axis");
}

PinholeIntrinsics intrinsics_from_fov(int width_px, int height_px, double hfov_deg) {
  PinholeIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * deg_to_rad(hfov_deg));
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * width_px;
  k.cy_px = 0.5 * height_px;
  return k;
}

Mat3 R_body_camera_forward() {
  Mat3 R;
  // Columns: camera x (right) = -body y, camera y (down) = -body z, camera z = body x.
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R;
}

PinholeCamera::PinholeCamera(const PinholeIntrinsics& k, const Pose& T_body_camera)
    : k_(k), T_body_camera_(T_body_camera) {}

PinholeCamera::PinholeCamera(const CameraOptions& o)
    : k_(intrinsics_from_fov(o.width_px, o.height_px, o.hfov_deg)), T_body_camera_() {
  T_body_camera_.setIdentity();
  T_body_camera_.linear() =
      rotation_from_ypr(deg_to_rad(o.mount_yaw_deg), deg_to_rad(o.mount_pitch_deg),
                        deg_to_rad(o.mount_roll_deg)) *
      R_body_camera_forward();
  T_body_camera_.translation() =
      Vec3(o.mount_xyz_m.at(0), o.mount_xyz_m.at(1), o.mount_xyz_m.at(2));
}

std::optional<Vec2> PinholeCamera::project(const Vec3& p) const {
  if (p.z() <= 1e-9) return std::nullopt;
  return Vec2(k_.fx_px * p.x() / p.z() + k_.cx_px, k_.fy_px * p.y() / p.z() + k_.cy_px);
}

Vec3 PinholeCamera::unproject(const Vec2& uv, double z) const {
  return Vec3((uv.x() - k_.cx_px) / k_.fx_px * z, (uv.y() - k_.cy_px) / k_.fy_px * z, z);
}

CameraOptions default_front_camera() {
  CameraOptions c;
  c.mount_xyz_m = {0.10, 0.0, 0.0};
  return c;
}

CameraOptions default_down_camera() {
  CameraOptions c;
  c.mount_xyz_m = {0.0, 0.0, -0.05};
  c.mount_pitch_deg = 90.0;
  return c;
}

}  // namespace thicket::core
