// The depth-based perception modes of the closed loop (Dey, Shankar, Zeng et al., sec.
// "Validation of Modules"): the front camera is rendered at the vehicle's pose and its depth
// map, per patch, becomes obstacle points:
//   groundtruth-depth  the renderer's depth (the ceiling: what a perfect predictor would give);
//   stereo-depth       SGBM on the rendered stereo pair (the paper's rover validation);
//   monocular          the trained predictor on the previous and the current frame, with one
//                      interpretation (single) or three (multiple: nominal, near, far).
// A patch's depth is the lower quartile of its pixels, as the predictor's labels; depths at or
// beyond the projection's max range (sky, far trees) give no point.
#pragma once

#include <memory>
#include <string>

#include "thicket/perception/depth_model.h"
#include "thicket/perception/patch_labels.h"
#include "thicket/perception/stereo.h"
#include "thicket/planning/points.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/flight_loop.h"

namespace thicket::sim {

class RenderedDepth : public Perception {
 public:
  // source: groundtruth or stereo.
  RenderedDepth(std::string source, const render::RenderOptions& render,
                const core::PinholeCamera& camera, const perception::PatchGridOptions& grid,
                const perception::PatchLabelOptions& labels,
                const perception::StereoOptions& stereo,
                const planning::ProjectionOptions& projection);
  std::string name() const override { return source_ + "-depth"; }
  int interpretations() const override { return 1; }
  std::vector<std::vector<core::Vec3>> perceive(const world::Forest& forest,
                                                const VehicleState& state) override;
  // The last per-patch depth map (rows x cols of the grid, metres).
  const cv::Mat& last_depth() const { return last_; }

 private:
  std::string source_;
  render::Renderer renderer_;
  core::PinholeCamera camera_;
  perception::PatchGrid grid_;
  perception::PatchLabelOptions labels_;
  perception::StereoOptions stereo_;
  planning::ProjectionOptions projection_;
  cv::Mat last_;
};

class MonocularDepth : public Perception {
 public:
  // prev_frame_dt_s: the previous frame is rendered where the vehicle was this long before
  // (its velocity extrapolated back), as a camera at 1 / prev_frame_dt_s frames per second.
  MonocularDepth(std::shared_ptr<const perception::DepthPredictor> predictor, bool multiple,
                 const render::RenderOptions& render, const core::PinholeCamera& camera,
                 const planning::ProjectionOptions& projection, double prev_frame_dt_s);
  std::string name() const override { return multiple_ ? "monocular-multiple" : "monocular"; }
  int interpretations() const override { return multiple_ ? 3 : 1; }
  std::vector<std::vector<core::Vec3>> perceive(const world::Forest& forest,
                                                const VehicleState& state) override;
  const perception::DepthMaps& last_maps() const { return last_; }
  const cv::Mat& last_image() const { return last_image_; }

 private:
  std::shared_ptr<const perception::DepthPredictor> predictor_;
  bool multiple_;
  render::Renderer renderer_;
  core::PinholeCamera camera_;
  planning::ProjectionOptions projection_;
  double prev_dt_s_;
  perception::DepthMaps last_;
  cv::Mat last_image_;
};

// The pose one period `dt_s` before `state`, from its velocity and angular velocity.
core::Pose pose_before(const VehicleState& state, double dt_s);

}  // namespace thicket::sim
