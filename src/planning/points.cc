#include "thicket/planning/points.h"

#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::planning {

void describe(core::ConfigSchema& s, const std::string& p, ProjectionOptions& o) {
  s.add(p + ".min_range_m", &o.min_range_m, "m", "depths below this are left out").min(0);
  s.add(p + ".max_range_m", &o.max_range_m, "m",
        "depths at or beyond this are left out (saturated: sky or nothing seen)")
      .min(0, true);
  s.add(p + ".stride_px", &o.stride_px, "px", "per-pixel depth maps: every stride-th pixel")
      .min(1)
      .max(64);
  s.add(p + ".min_height_m", &o.min_height_m, "m",
        "points lower than this relative to the body origin (local z) are left out");
  s.check(p + ".max_range_m", "must be > min_range_m",
          [&o] { return o.max_range_m > o.min_range_m; });
}

std::vector<core::Vec3> project_to_points(const cv::Mat& depth_m, const core::PinholeCamera& camera,
                                          const core::Pose& T_local_body,
                                          const ProjectionOptions& opts) {
  core::validate(opts, "planning.points");
  if (depth_m.empty() || depth_m.type() != CV_32FC1) {
    throw core::InputError("project_to_points: the depth map must be a non-empty CV_32F image");
  }
  const int w = camera.width(), h = camera.height();
  int patch_px = 0;
  if (depth_m.cols == w && depth_m.rows == h) {
    patch_px = 1;
  } else if (w % depth_m.cols == 0 && h % depth_m.rows == 0 &&
             w / depth_m.cols == h / depth_m.rows) {
    patch_px = w / depth_m.cols;
  } else {
    throw core::InputError("project_to_points: a depth map of " + std::to_string(depth_m.cols) +
                           "x" + std::to_string(depth_m.rows) +
                           " is neither per pixel nor per square patch of a " + std::to_string(w) +
                           "x" + std::to_string(h) + " camera");
  }
  const int stride = patch_px == 1 ? std::max(1, opts.stride_px) : 1;
  const core::Pose T_local_camera = T_local_body * camera.T_body_camera();
  std::vector<core::Vec3> out;
  out.reserve(static_cast<std::size_t>((depth_m.rows / stride + 1) * (depth_m.cols / stride + 1)));
  for (int r = 0; r < depth_m.rows; r += stride) {
    const float* row = depth_m.ptr<float>(r);
    for (int c = 0; c < depth_m.cols; c += stride) {
      const double z = row[c];
      if (!std::isfinite(z) || z <= 0 || z < opts.min_range_m || z >= opts.max_range_m) continue;
      const core::Vec2 uv((c + 0.5) * patch_px, (r + 0.5) * patch_px);
      const core::Vec3 q = T_local_camera * camera.unproject(uv, z);
      if (q.z() - T_local_body.translation().z() < opts.min_height_m) continue;
      out.push_back(q);
    }
  }
  return out;
}

}  // namespace thicket::planning
