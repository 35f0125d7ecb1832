#include "thicket/sim/depth_perception.h"

#include <Eigen/Geometry>
#include <limits>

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

RenderedDepth::RenderedDepth(std::string source, const render::RenderOptions& render,
                             const core::PinholeCamera& camera,
                             const perception::PatchGridOptions& grid,
                             const perception::PatchLabelOptions& labels,
                             const perception::StereoOptions& stereo,
                             const planning::ProjectionOptions& projection)
    : source_(std::move(source)),
      renderer_(render),
      camera_(camera),
      grid_(camera.width(), camera.height(), grid),
      labels_(labels),
      stereo_(stereo),
      projection_(projection) {
  if (source_ != "groundtruth" && source_ != "stereo") {
    throw core::InputError("depth perception: source " + source_ +
                           ": expected groundtruth or stereo");
  }
}

std::vector<std::vector<core::Vec3>> RenderedDepth::perceive(const world::Forest& forest,
                                                             const VehicleState& state) {
  const core::Pose T_world_camera = state.T_world_body * camera_.T_body_camera();
  cv::Mat depth;
  if (source_ == "groundtruth") {
    depth = renderer_.render(forest, camera_, T_world_camera).depth_m;
  } else {
    const auto pair = renderer_.render_stereo(forest, camera_, T_world_camera);
    const cv::Mat disparity = perception::compute_disparity(pair.left.bgr, pair.right.bgr, stereo_);
    depth =
        perception::disparity_to_depth(disparity, camera_.intrinsics().fx_px, pair.baseline_m, 0.0);
    // No match is unknown, not sky.
    depth.setTo(std::numeric_limits<float>::quiet_NaN(),
                depth == std::numeric_limits<float>::infinity());
  }
  const auto labels = perception::patch_depth_labels(depth, grid_, labels_);
  last_ = cv::Mat(grid_.rows(), grid_.cols(), CV_32F);
  std::copy(labels.begin(), labels.end(), last_.ptr<float>());
  return {planning::project_to_points(last_, camera_, state.T_world_body, projection_)};
}

MonocularDepth::MonocularDepth(std::shared_ptr<const perception::DepthPredictor> predictor,
                               bool multiple, const render::RenderOptions& render,
                               const core::PinholeCamera& camera,
                               const planning::ProjectionOptions& projection,
                               double prev_frame_dt_s)
    : predictor_(std::move(predictor)),
      multiple_(multiple),
      renderer_(render),
      camera_(camera),
      projection_(projection),
      prev_dt_s_(prev_frame_dt_s) {
  if (!predictor_) throw core::InputError("monocular perception: no depth model");
}

std::vector<std::vector<core::Vec3>> MonocularDepth::perceive(const world::Forest& forest,
                                                              const VehicleState& state) {
  const core::Pose T_body_camera = camera_.T_body_camera();
  const cv::Mat prev =
      renderer_.render(forest, camera_, pose_before(state, prev_dt_s_) * T_body_camera).bgr;
  last_image_ = renderer_.render(forest, camera_, state.T_world_body * T_body_camera).bgr;
  last_ = predictor_->predict(prev, last_image_);
  std::vector<std::vector<core::Vec3>> out;
  out.push_back(
      planning::project_to_points(last_.nominal, camera_, state.T_world_body, projection_));
  if (multiple_) {
    out.push_back(
        planning::project_to_points(last_.near, camera_, state.T_world_body, projection_));
    out.push_back(planning::project_to_points(last_.far, camera_, state.T_world_body, projection_));
  }
  return out;
}

}  // namespace thicket::sim
