// Sensor readings as a real vehicle gives them: the only inputs the flight stack sees.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <utility>
#include <vector>

#include "thicket/core/camera.h"
#include "thicket/core/geometry.h"

namespace thicket::core {

// Time is seconds as double everywhere (`_s` suffix).
using Seconds = double;

struct ImuSample {
  Seconds t_s = 0;
  Vec3 gyro_rad_s = Vec3::Zero();  // angular rate in the body frame
  Vec3 accel_m_s2 = Vec3::Zero();  // specific force in the body frame (gravity included)
};

struct SonarReading {
  Seconds t_s = 0;
  double range_m = 0;  // along the body's down axis
  bool valid = false;  // false: nothing within the maximum range
};

// Cumulative counts of the four wheels: front left, front right, rear left, rear right.
struct EncoderReading {
  Seconds t_s = 0;
  std::array<std::int64_t, 4> counts{0, 0, 0, 0};
};

// A camera image with the intrinsics and mount it was taken with.
struct CameraFrame {
  Seconds t_s = 0;  // capture time
  cv::Mat image;    // 8-bit BGR or grey
  PinholeIntrinsics intrinsics;
  Pose T_body_camera = Pose::Identity();
};

// `image` taken by `camera` at t_s.
inline CameraFrame camera_frame(const PinholeCamera& camera, Seconds t_s, cv::Mat image) {
  return {t_s, std::move(image), camera.intrinsics(), camera.T_body_camera()};
}

// A depth image (stereo, lidar or any depth sensor): z along the optical axis in metres,
// CV_32F, per pixel of `intrinsics`; NaN where nothing was measured, +inf for nothing in range.
struct DepthFrame {
  Seconds t_s = 0;
  cv::Mat depth_m;
  PinholeIntrinsics intrinsics;
  Pose T_body_camera = Pose::Identity();
};

// Obstacle points seen at t_s, in the body frame of that time (known obstacles, motion
// capture, hardware-in-the-loop virtual obstacles).
struct PointSet {
  Seconds t_s = 0;
  std::vector<Vec3> p_body;
};

// A pose from outside the stack (motion capture, a VIO, the simulator's truth).
struct PoseReading {
  Seconds t_s = 0;
  Pose T_world_body = Pose::Identity();
};

}  // namespace thicket::core
