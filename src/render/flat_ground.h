// Shading of flat ground (z = 0) seen by a pinhole camera above it. Along an image row the
// ray direction changes linearly, so a pixel costs one division; four pixels at a time go
// through SIMD (OpenCV universal intrinsics) with the same arithmetic as the scalar path.
#pragma once

#include <functional>
#include <opencv2/core.hpp>

#include "shading.h"
#include "thicket/core/camera.h"
#include "thicket/render/ground_texture.h"

namespace thicket::render::detail {

class FlatGround {
 public:
  // The camera must be above the ground (T_world_camera z > 0).
  FlatGround(const GroundTexture& texture, const Haze& haze, const Illumination& light,
             const core::PinholeIntrinsics& K, const core::Pose& T_world_camera, double range_m);

  // Shades pixel (u, v) as ground (colour, depth z, class); false when its ray does not meet
  // the ground nearer than the range, and then writes nothing.
  bool pixel(int u, int v, cv::Vec3b* bgr, float* depth, uchar* cls);
  // Shades pixels [u0, u1) of row v (row pointers); calls miss(u, v) for those that do not
  // see the ground.
  void run(int v, int u0, int u1, cv::Vec3b* bgr, float* depth, uchar* cls,
           const std::function<void(int, int)>& miss);

 private:
  struct Row {
    core::Vec3 start;  // unnormalised direction (camera z = 1) at u = 0
    float rx, ry, rz, yc2;
  };
  Row row(int v) const;
  bool pixel(const Row& r, int u, cv::Vec3b* bgr, float* depth, uchar* cls);
  void shade(const Row& r, int u, float t, float z, const float albedo_bgr[3], cv::Vec3b* bgr,
             float* depth, uchar* cls) const;

  const GroundTexture& texture_;
  const Haze& haze_;
  const core::PinholeIntrinsics K_;
  const core::Mat3 R_;
  const core::Vec3 step_;  // direction change per pixel along a row
  float ox_, oy_, oz_, sx_, sy_, sz_, xc0_, inv_fx_, inv_fx_oz_, range_;
  float light_[3], haze_rgb_[3];  // BGR
  Vec3 light_rgb_;
  GroundTexture::Sampler sampler_;  // levels of the last footprint
  int row_v_ = -1;                  // the row last set up, for single pixels
  Row row_{};
};

}  // namespace thicket::render::detail
