// The downward-camera pose estimate in the simulated loop (Dey, Shankar, Zeng et al., sec.
// "Pose Estimation": the pure pursuit controller gets "the current pose of the vehicle from
// the optical flow-based pose estimation system"): the true motion is sampled by the simulated
// IMU and sonar at their rates and by the downward camera (rendered) at camera_rate_hz, and
// fed to odometry::FlowOdometry; its relative pose is anchored on the start pose.
//
// Anchoring: the odometry frame is gravity-aligned with x along the body's heading at its
// first sample, so the estimate is T_world_odom * T_odom_body with T_world_odom the start's
// position and yaw. Position and yaw come from the odometry's integration, roll and pitch from
// its attitude filter; between camera frames the position is carried on at the odometry's
// velocity. reset() re-anchors on a given pose with a fresh odometry.
//
// Gyro calibration: the constructor simulates the vehicle at rest (level, at the start
// position and yaw) for gyro_calibration_s before t = 0 and calibrates the gyro bias from
// those samples, as an autopilot does at boot; reset() reuses that calibration.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "thicket/core/camera.h"
#include "thicket/core/random.h"
#include "thicket/odometry/flow_odometry.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/imu.h"
#include "thicket/sim/sonar.h"
#include "thicket/sim/vehicle_state.h"
#include "thicket/world/forest.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct FlowPoseOptions {
  double camera_rate_hz = 20.0;     // downward frames rendered and tracked per second
  double gyro_calibration_s = 2.0;  // at rest before the start: gyro bias calibration (0: none)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, FlowPoseOptions& opts);

class FlowPoseEstimator {
 public:
  // The true state at any time of the interval being advanced over.
  using TruthAt = std::function<VehicleState(double t_s)>;

  // Draws the IMU's biases and the calibration samples from an Rng seeded with `seed` (IMU and
  // sonar noise come from it too). Throws core::InputError as the renderer (a ground image it
  // cannot read) and the odometry (a grid that does not fit the camera) do.
  FlowPoseEstimator(const FlowPoseOptions& opts, const render::RenderOptions& render,
                    const core::PinholeCamera& down_camera, const ImuOptions& imu,
                    const SonarOptions& sonar, const odometry::FlowOdometryOptions& odometry,
                    const core::Pose& T_world_body_start, std::uint64_t seed);

  // Called every control step with the true state at t_s (increasing): the sensors sample the
  // motion interpolated between the previous step's state and this one (position, velocity,
  // rates and acceleration linearly, attitude by slerp). The first call after construction or
  // reset() starts the sensors at t_s.
  void step(const world::Forest& forest, const VehicleState& truth, double t_s);
  // As step, with the truth given as a function: every sensor time in (previous t, t_s] (in
  // [t_s, t_s] on the first call) is sampled from truth_at, in time order; each camera frame
  // after the IMU and sonar samples up to its time.
  void advance(const world::Forest& forest, const TruthAt& truth_at, double t_s);

  // The estimated body pose in the world frame at the last step's time.
  core::Pose T_world_body() const;
  // The vehicle was put at T_world_body (e.g. after a collision): the estimate is set to it,
  // the odometry starts afresh (no tracking, pose or velocity kept) at the next step.
  void reset(const core::Pose& T_world_body);

  long frames() const { return frames_; }          // rendered downward frames
  long updates() const { return updates_; }        // frames that gave an odometry update
  long ok_updates() const { return ok_updates_; }  // updates of quality ok
  double ok_share() const {
    return updates_ > 0 ? static_cast<double>(ok_updates_) / static_cast<double>(updates_) : 0.0;
  }
  // The update of the last frame (nullopt when it only started tracking, or before any).
  const std::optional<odometry::FlowUpdate>& last_update() const { return last_update_; }
  double last_update_ms() const { return last_update_ms_; }  // wall time of its add_frame
  const odometry::FlowOdometry& odometry() const { return *odo_; }
  const Imu& imu() const { return imu_; }
  const core::Vec3& gyro_bias_estimate_rad_s() const { return gyro_bias_rad_s_; }
  const core::Pose& T_world_odom() const { return T_world_odom_; }
  const FlowPoseOptions& options() const { return opts_; }

 private:
  void start_odometry(const core::Pose& T_world_body);

  const FlowPoseOptions opts_;
  const render::Renderer renderer_;
  const core::PinholeCamera camera_;
  const odometry::FlowOdometryOptions odo_opts_;
  core::Rng rng_;
  Imu imu_;
  const Sonar sonar_;
  std::optional<odometry::FlowOdometry> odo_;
  std::vector<core::ImuSample> at_rest_;
  core::Vec3 gyro_bias_rad_s_ = core::Vec3::Zero();

  core::Pose T_world_odom_ = core::Pose::Identity();
  core::Pose T_reset_ = core::Pose::Identity();  // the estimate until the first frame
  bool started_ = false;                         // sensors running since t0_s_
  double t0_s_ = 0, t_s_ = 0;                    // start of the schedules, last step
  long k_imu_ = 0, k_sonar_ = 0, k_camera_ = 0;  // next sample of each schedule
  bool has_frame_ = false;                       // a frame since the start
  double t_frame_s_ = 0;
  std::optional<VehicleState> prev_truth_;
  double prev_t_s_ = 0;

  long frames_ = 0, updates_ = 0, ok_updates_ = 0;
  std::optional<odometry::FlowUpdate> last_update_;
  double last_update_ms_ = 0;
};

}  // namespace thicket::sim
