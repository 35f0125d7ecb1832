// Pinhole camera model with a mount pose on the body (Hartley and Zisserman, ch. 6).
// Camera frame is OpenCV's: x right, y down, z along the optical axis.
#pragma once

#include <optional>
#include <vector>

#include "thicket/core/geometry.h"

namespace thicket::core {

class ConfigSchema;

struct PinholeIntrinsics {
  int width_px = 320;
  int height_px = 240;
  double fx_px = 0;
  double fy_px = 0;
  double cx_px = 0;
  double cy_px = 0;
};

// Options of one camera: image size, field of view and where it sits on the body.
struct CameraOptions {
  int width_px = 320;                        // image width
  int height_px = 240;                       // image height
  double hfov_deg = 75.0;                    // horizontal field of view (square pixels)
  std::vector<double> mount_xyz_m{0, 0, 0};  // camera centre in the body frame
  // Direction of the optical axis relative to body forward, as yaw, pitch, roll
  // (rotation_from_ypr): pitch 90 looks straight down.
  double mount_yaw_deg = 0.0;
  double mount_pitch_deg = 0.0;
  double mount_roll_deg = 0.0;
};

// The vehicle's cameras by default (the keys render.front_camera and render.down_camera):
// forward, a PlayStation Eye at QVGA (about 75 degrees horizontal) 0.1 m ahead of the body
// origin; downward, 0.05 m below it, image top towards body forward.
CameraOptions default_front_camera();
CameraOptions default_down_camera();

// Registers `opts` under `prefix` (e.g. "render.front_camera").
void describe(ConfigSchema& schema, const std::string& prefix, CameraOptions& opts);

class PinholeCamera {
 public:
  PinholeCamera(const PinholeIntrinsics& k, const Pose& T_body_camera);
  explicit PinholeCamera(const CameraOptions& opts);

  const PinholeIntrinsics& intrinsics() const { return k_; }
  int width() const { return k_.width_px; }
  int height() const { return k_.height_px; }
  const Pose& T_body_camera() const { return T_body_camera_; }

  // Pixel (u right, v down; pixel centres at integer + 0.5) of a camera-frame point in front
  // of the camera; nullopt behind it. The pixel may lie outside the image.
  std::optional<Vec2> project(const Vec3& p_camera) const;
  // The camera-frame point at pixel (u, v) with depth z along the optical axis.
  Vec3 unproject(const Vec2& uv, double z) const;
  // Direction through pixel (u, v) with unit z component.
  Vec3 direction(const Vec2& uv) const { return unproject(uv, 1.0); }
  bool in_image(const Vec2& uv) const {
    return uv.x() >= 0 && uv.y() >= 0 && uv.x() < k_.width_px && uv.y() < k_.height_px;
  }

 private:
  PinholeIntrinsics k_;
  Pose T_body_camera_;
};

// Intrinsics from size and horizontal field of view, principal point at the centre.
PinholeIntrinsics intrinsics_from_fov(int width_px, int height_px, double hfov_deg);

// Rotation taking camera coordinates (x right, y down, z forward) to body coordinates
// (x forward, y left, z up) for a camera that looks along body x.
Mat3 R_body_camera_forward();

}  // namespace thicket::core
