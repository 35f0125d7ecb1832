// Shading of flat ground (z = 0) seen by a pinhole camera above it. Along an image row the
// ray direction changes linearly, so a pixel costs one division; the geometry of four pixels
// at a time, and their texels and haze, go through SSE2 with the same arithmetic as the
// scalar path.
#pragma once

#include <opencv2/core.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// An 8-pixel AVX2 path, chosen at run time, where the compiler can target it per function.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define THICKET_FLAT_GROUND_AVX2 1
#else
#define THICKET_FLAT_GROUND_AVX2 0
#endif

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
  // the ground nearer than the range, and then writes nothing. Pointers are to pixel u.
  bool pixel(int u, int v, cv::Vec3b* bgr, float* depth, uchar* cls);
  // Shades the pixels [u0, u1) of row v (row pointers) that see the ground; the others go
  // to `missed` (room for u1 - u0), and their number is returned.
  int run(int v, int u0, int u1, cv::Vec3b* bgr, float* depth, uchar* cls, int* missed);

 private:
  struct Row {
    core::Vec3 start;  // unnormalised direction (camera z = 1) at u = 0
    float rx, ry, rz, yc2;
  };
  const Row& row(int v);
  bool pixel(const Row& r, int u, cv::Vec3b* bgr, float* depth, uchar* cls);
  void set_sampler(double footprint_m);
  // Colour of ground at world (x, y) and distance t seen by pixel u of row r.
  void shade(const Row& r, int u, float x, float y, float t, cv::Vec3b* bgr) const;
#if defined(__SSE2__)
  // As shade() for four pixels side by side, nearer than the haze's near limit and within
  // the current sampler's levels; `last`: the fourth is the last pixel of its run.
  void shade4(__m128 wx, __m128 wy, __m128 t, cv::Vec3b* bgr, bool last) const;
  // Shades pixels [u, u + 4) of row r when they all see the ground nearer than the haze's
  // near limit within one sampler's levels; false (and nothing written) otherwise.
  bool group4(const Row& r, int u, bool last, cv::Vec3b* bgr, float* depth, uchar* cls);
#endif
#if THICKET_FLAT_GROUND_AVX2
  // As group4() for groups of 8 from u on in the run [u0, u1) (of 8 or more pixels), with
  // AVX2 (flat_ground_avx2.cc): returns where the first group that cannot be so shaded
  // starts, or u1.
  int run8(const Row& r, int u0, int u, int u1, cv::Vec3b* bgr, float* depth, uchar* cls);
  bool avx2_ = false;
#endif

  const GroundTexture& texture_;
  const Haze& haze_;
  const core::PinholeIntrinsics K_;
  const core::Mat3 R_;
  const core::Vec3 step_;  // direction change per pixel along a row
  float ox_, oy_, oz_, sx_, sy_, sz_, xc0_, inv_fx_, inv_fx_oz_, range_;
  float light_[4], haze_rgb_[4];  // BGR and 0
  Vec3 light_rgb_;
  GroundTexture::Sampler sampler_;    // levels of the last footprint
  float foot_lo_ = 0, foot_hi_ = -1;  // its footprint bounds, for float footprints
  bool simd_levels_ = false;          // its levels suit shade4()
  int row_v_ = -1;                    // the row last set up
  Row row_{};
};

}  // namespace thicket::render::detail
