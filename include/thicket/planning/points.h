// Depth maps to points (Dey, Shankar, Zeng et al., "Vision and Learning for Deliberative
// Monocular Cluttered Flight", sec. "Planning and Control": the predicted depth is projected
// to a point cloud for the receding-horizon module).
//
// A depth map holds z along the optical axis (m), CV_32F, either per pixel (the camera's size)
// or per patch (rows x cols of a square patch grid whose patch side divides the image: each
// value stands for its patch centre). Each kept value becomes the point
//   p_local = T_local_body * T_body_camera * unproject(pixel centre, z).
// NaN, +-inf, z <= 0, z < min_range_m and z >= max_range_m (saturated: nothing seen there,
// e.g. sky) are left out.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/core/camera.h"
#include "thicket/core/geometry.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::planning {

struct ProjectionOptions {
  double min_range_m = 0.1;   // depths below this are left out
  double max_range_m = 20.0;  // depths at or beyond this are left out (saturated or sky)
  int stride_px = 1;          // per-pixel maps: use every stride-th pixel in u and v
  double min_height_m = -1e9;  // points lower than this below the body origin (local z) are
                               // left out: the ground, for a vehicle that drives on it
};

void describe(core::ConfigSchema& schema, const std::string& prefix, ProjectionOptions& opts);

// Points in the local frame of a depth map seen by `camera` from body pose T_local_body.
// Throws core::InputError when the map is not CV_32F of the camera's size or of a patch grid
// that divides it.
std::vector<core::Vec3> project_to_points(const cv::Mat& depth_m, const core::PinholeCamera& camera,
                                          const core::Pose& T_local_body,
                                          const ProjectionOptions& opts = {});

}  // namespace thicket::planning
