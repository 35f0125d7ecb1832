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

// Pixel bounds of a primitive, row by row: up to four half-planes in the image (for a
// cylinder the wedge between the two planes through the camera centre tangent to its
// infinite surface, and the slab across its axis that holds the images of its end spheres)
// and, for a sphere in front of the lens plane, the cone of rays that meet it. No ray
// outside them can hit the primitive.
struct Outline {
  // Half-plane a (u + 0.5) + b (v + 0.5) + c >= 0 of pixels (u, v), as a bound on u per row:
  // u >= k v + m (kLower), u <= k v + m (kUpper), or k (v + 0.5) + m >= 0 (kRow).
  struct Plane {
    enum Kind : std::uint8_t { kLower, kUpper, kRow } kind = kRow;
    double k = 0, m = 0;
  };
  static constexpr double kMarginPx = 1e-3;  // against rounding
  int planes = 0;
  Plane plane[4];
  // The cone: (c . d)^2 >= k |d|^2 for d = ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1).
  bool cone = false;
  double c0 = 0, c1 = 0, c2 = 0, k = 0, fx = 1, fy = 1, cx = 0, cy = 0;

  void add_plane(double a, double b, double c) {
    Plane& p = plane[planes++];
    if (std::abs(a) > 1e-12 * std::abs(b)) {
      p.kind = a > 0 ? Plane::kLower : Plane::kUpper;
      p.k = -b / a, p.m = -(0.5 * b + c) / a - 0.5 + (a > 0 ? -kMarginPx : kMarginPx);
    } else {
      p.kind = Plane::kRow, p.k = b, p.m = c + kMarginPx * std::abs(b);
    }
  }
  // Narrows [lo, hi] to the pixels of row v inside; false when none are.
  bool clip(int v, int& lo, int& hi) const {
    const double vd = v;
    for (int i = 0; i < planes; ++i) {
      const Plane& p = plane[i];
      const double u = std::min(std::max(p.k * vd + p.m, -1e9), 1e9);
      if (p.kind == Plane::kLower) {
        lo = std::max(lo, ceil_int(u));
      } else if (p.kind == Plane::kUpper) {
        hi = std::min(hi, floor_int(u));
      } else if (p.k * (vd + 0.5) + p.m < 0) {
        return false;
      }
    }
    if (cone) {
      const double y = (vd + 0.5 - cy) / fy, beta = c1 * y + c2, gamma = y * y + 1;
      const double a2 = c0 * c0 - k;  // < 0: the cone meets the image plane in an ellipse
      const double disc = c0 * beta * c0 * beta - a2 * (beta * beta - k * gamma);
      if (disc < 0) return false;
      const double sq = std::sqrt(disc);
      const double x_lo = (-c0 * beta + sq) / a2, x_hi = (-c0 * beta - sq) / a2;
      lo = std::max(lo, ceil_int(std::max(x_lo * fx + cx - 0.5 - kMarginPx, -1e9)));
      hi = std::min(hi, floor_int(std::min(x_hi * fx + cx - 0.5 + kMarginPx, 1e9)));
    }
    return lo <= hi;
  }
  // For |x| < 2^31, without a library call.
  static int floor_int(double x) {
    const int i = static_cast<int>(x);
    return i - (x < i);
  }
  static int ceil_int(double x) {
    const int i = static_cast<int>(x);
    return i + (x > i);
  }
};

// A primitive as one screen tile sees it: the bounding box of its image, nearest first.
struct Candidate {
  std::uint32_t slot;                   // index into TileGrid::prims and outlines
  float lower_bound_m;                  // no point of the primitive is nearer the camera
  std::int16_t u_lo, u_hi, v_lo, v_hi;  // pixels whose centre may see it (inclusive)
  // The pixels [lo, hi] of row v within [u0, u1) inside the box and the outline; false when
  // there are none.
  bool span(int v, int u0, int u1, const Outline& outline, int& lo, int& hi) const {
    if (v < v_lo || v > v_hi) return false;
    lo = std::max(u0, static_cast<int>(u_lo)), hi = std::min(u1 - 1, static_cast<int>(u_hi));
    return outline.clip(v, lo, hi);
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
