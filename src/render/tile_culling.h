// Culling of the forest's primitives into screen tiles by their exact projected bounds
// (a tiled form of the bounding-volume culling of Rubin and Whitted, SIGGRAPH 1980), so
// that a pixel tests only the few primitives that can cover it, nearest first.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "camera_primitive.h"
#include "thicket/core/camera.h"
#include "thicket/world/forest.h"

namespace thicket::render::detail {

// Bounds from a primitive's outline, row by row: for a cylinder the wedge between the two
// planes through the camera centre tangent to its (infinite) surface, for a sphere in front
// of the lens plane the cone of rays that meet it. Rays outside them cannot hit it.
struct Outline {
  // Half-planes a (u + 0.5) + b (v + 0.5) + c >= 0 of pixels (u, v).
  int planes = 0;
  double a[2] = {0, 0}, b[2] = {0, 0}, c[2] = {0, 0};
  // The cone: (c . d)^2 >= k |d|^2 for d = ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1).
  bool cone = false;
  double c0 = 0, c1 = 0, c2 = 0, k = 0, fx = 1, fy = 1, cx = 0, cy = 0;
  // Narrows [lo, hi] to the pixels of row v inside; false when none are.
  bool clip(int v, int& lo, int& hi) const {
    constexpr double kMarginPx = 1e-3;  // against rounding
    const double vc = v + 0.5;
    for (int i = 0; i < planes; ++i) {
      const double rest = b[i] * vc + c[i];
      if (std::abs(a[i]) > 1e-12 * std::abs(b[i])) {
        const double u = -rest / a[i] - 0.5;  // the boundary, as a pixel index
        if (a[i] > 0) {
          lo = std::max(lo, static_cast<int>(std::ceil(std::max(u - kMarginPx, -1e9))));
        } else {
          hi = std::min(hi, static_cast<int>(std::floor(std::min(u + kMarginPx, 1e9))));
        }
      } else if (rest < -kMarginPx * std::abs(b[i])) {
        return false;
      }
    }
    if (cone) {
      const double y = (vc - cy) / fy, beta = c1 * y + c2, gamma = y * y + 1;
      const double a2 = c0 * c0 - k;  // < 0: the cone meets the image plane in an ellipse
      const double disc = c0 * beta * c0 * beta - a2 * (beta * beta - k * gamma);
      if (disc < 0) return false;
      const double sq = std::sqrt(disc);
      const double x_lo = (-c0 * beta + sq) / a2, x_hi = (-c0 * beta - sq) / a2;
      lo = std::max(lo,
                    static_cast<int>(std::ceil(std::max(x_lo * fx + cx - 0.5 - kMarginPx, -1e9))));
      hi = std::min(hi,
                    static_cast<int>(std::floor(std::min(x_hi * fx + cx - 0.5 + kMarginPx, 1e9))));
    }
    return lo <= hi;
  }
};

// A primitive as one screen tile sees it. Its image lies inside the bounding box and within
// the hull of the discs around its end spheres' images: within width(s) of the point a + s
// (b - a) nearest to it on the segment a-b, where width(s) = min(w0 + s dw, w_max).
struct Candidate {
  std::uint32_t slot;                   // index into TileGrid::prims
  float lower_bound_m;                  // no point of the primitive is nearer the camera
  std::int16_t u_lo, u_hi, v_lo, v_hi;  // pixels whose centre may see it (inclusive)
  float au, av, du, dv, inv_len2;       // segment a + s (du, dv), s in [0, 1]
  float w0, dw, w_max;                  // width along it, px
  bool in_box(int u, int v) const { return u >= u_lo && u <= u_hi && v >= v_lo && v <= v_hi; }
  // Tighter than in_box: within the width of the segment.
  bool covers(int u, int v) const {
    if (!in_box(u, v)) return false;
    const float pu = static_cast<float>(u) + 0.5f - au, pv = static_cast<float>(v) + 0.5f - av;
    const float s = std::clamp((pu * du + pv * dv) * inv_len2, 0.0f, 1.0f);
    const float eu = pu - s * du, ev = pv - s * dv;
    const float w = std::min(w0 + s * dw, w_max);
    return eu * eu + ev * ev <= w * w;
  }
  // The pixels [lo, hi] of row v within [u0, u1) that covers() accepts (an interval: the
  // region is convex); false when there are none.
  // Within the outline too.
  bool span(int v, int u0, int u1, const Outline& outline, int& lo, int& hi) const {
    if (v < v_lo || v > v_hi) return false;
    lo = std::max(u0, static_cast<int>(u_lo)), hi = std::min(u1 - 1, static_cast<int>(u_hi));
    if (!outline.clip(v, lo, hi)) return false;
    while (lo <= hi && !covers(lo, v)) ++lo;
    while (hi > lo && !covers(hi, v)) --hi;
    return lo <= hi;
  }
};

struct TileGrid {
  int tile_px = 16, nx = 0, ny = 0;
  std::vector<std::vector<Candidate>> tiles;  // row-major, each sorted by lower_bound_m
  std::vector<CameraPrimitive> prims;         // the primitives the tiles refer to
  std::vector<Outline> outlines;              // theirs
  const std::vector<Candidate>& at(int tx, int ty) const {
    return tiles[static_cast<std::size_t>(ty * nx + tx)];
  }
};

// The primitives (crowns too unless skip_crowns) within range_m that a pinhole camera at
// T_world_camera may see, in the tiles their image may cover.
TileGrid cull_into_tiles(const world::Forest& forest, const core::PinholeIntrinsics& K,
                         const core::Pose& T_world_camera, double range_m, bool skip_crowns,
                         int tile_px);

}  // namespace thicket::render::detail
