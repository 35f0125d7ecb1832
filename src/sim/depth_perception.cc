#include "thicket/sim/depth_perception.h"

#include <Eigen/Geometry>

#include "thicket/core/errors.h"

namespace thicket::sim {

core::Pose pose_before(const VehicleState& state, double dt_s) {
  core::Pose T = state.T_world_body;
  T.translation() -= dt_s * state.v_world_m_s;
  const double angle = state.omega_body_rad_s.norm() * dt_s;
  if (angle > 0) {
    T.linear() = T.linear() *
                 Eigen::AngleAxisd(-angle, state.omega_body_rad_s.normalized()).toRotationMatrix();
  }
  return T;
}

RenderedDepth::RenderedDepth(DepthSource source, const render::RenderOptions& render,
                             const core::PinholeCamera& camera,
                             const perception::StereoOptions& stereo)
    : source_(source), renderer_(render), camera_(camera), stereo_(stereo) {}

void RenderedDepth::capture(const world::Forest& forest, const VehicleState& truth, double t_s,
                            StackLink& stack) {
  const core::Pose T_world_camera = truth.T_world_body * camera_.T_body_camera();
  core::DepthFrame f;
  f.t_s = t_s;
  f.intrinsics = camera_.intrinsics();
  f.T_body_camera = camera_.T_body_camera();
  if (source_ == DepthSource::kGroundTruth) {
    f.depth_m = renderer_.render(forest, camera_, T_world_camera).depth_m;
  } else {
    const auto pair = renderer_.render_stereo(forest, camera_, T_world_camera);
    const cv::Mat disparity = perception::compute_disparity(pair.left.bgr, pair.right.bgr, stereo_);
    // No match is unknown, not sky.
    f.depth_m = perception::disparity_to_depth(disparity, camera_.intrinsics().fx_px,
                                               pair.baseline_m, 0.0, perception::NoMatch::kNaN);
  }
  stack.add_depth(f);
}

FrontCamera::FrontCamera(const render::RenderOptions& render, const core::PinholeCamera& camera,
                         double prev_frame_dt_s, bool pairs)
    : renderer_(render), camera_(camera), prev_dt_s_(prev_frame_dt_s), pairs_(pairs) {
  if (!(prev_frame_dt_s > 0)) throw core::InputError("front camera: frame spacing must be > 0");
}

void FrontCamera::capture(const world::Forest& forest, const VehicleState& truth, double t_s,
                          StackLink& stack) {
  const core::Pose T_body_camera = camera_.T_body_camera();
  if (pairs_) {
    stack.add_front_frame(core::camera_frame(
        camera_, t_s - prev_dt_s_,
        renderer_.render(forest, camera_, pose_before(truth, prev_dt_s_) * T_body_camera).bgr));
  }
  last_image_ = renderer_.render(forest, camera_, truth.T_world_body * T_body_camera).bgr;
  stack.add_front_frame(core::camera_frame(camera_, t_s, last_image_));
}

}  // namespace thicket::sim
