// Culling of the forest's primitives into screen tiles by their exact projected bounds
// (a tiled form of the bounding-volume culling of Rubin and Whitted, SIGGRAPH 1980), so
// that a pixel tests only the few primitives that can cover it, nearest first.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "camera_primitive.h"
#include "thicket/core/camera.h"
#include "thicket/world/forest.h"

namespace thicket::render::detail {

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
  bool span(int v, int u0, int u1, int& lo, int& hi) const {
    if (v < v_lo || v > v_hi) return false;
    lo = std::max(u0, static_cast<int>(u_lo)), hi = std::min(u1 - 1, static_cast<int>(u_hi));
    while (lo <= hi && !covers(lo, v)) ++lo;
    while (hi > lo && !covers(hi, v)) --hi;
    return lo <= hi;
  }
};

struct TileGrid {
  int tile_px = 16, nx = 0, ny = 0;
  std::vector<std::vector<Candidate>> tiles;  // row-major, each sorted by lower_bound_m
  std::vector<CameraPrimitive> prims;         // the primitives the tiles refer to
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
