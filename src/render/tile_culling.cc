#include "tile_culling.h"

#include <cmath>

#include "thicket/core/random.h"

namespace thicket::render::detail {
namespace {

using core::Mat3;
using core::Vec3;
using world::Primitive;

// Pixel interval [lo, hi) covered along one image axis by a sphere at (a, z) of radius r < z,
// in front of the camera: its tangents from the camera centre are at tan(theta -+ alpha),
// tan(theta) = a / z, sin(alpha) = r / sqrt(a^2 + z^2), so at (a s -+ r z) / (z s +- a r)
// with s = sqrt(a^2 + z^2 - r^2) (both denominators > 0 as z > r).
void sphere_extent(double a, double z, double r, double f, double c0, double& lo, double& hi) {
  const double s = std::sqrt(a * a + z * z - r * r);
  lo = f * (a * s - r * z) / (z * s + a * r) + c0;
  hi = f * (a * s + r * z) / (z * s - a * r) + c0;
}

// The outline bounds of a cylinder a-b or a sphere at a (b = a) of radius r, camera frame.
Outline outline_of(const Vec3& a, const Vec3& b, double r, bool sphere,
                   const core::PinholeIntrinsics& K) {
  Outline out;
  if (sphere) {
    const double k = a.squaredNorm() - r * r;
    if (a.z() > r && k > 0) {
      out.cone = true;
      out.c0 = a.x(), out.c1 = a.y(), out.c2 = a.z(), out.k = k;
      out.fx = K.fx_px, out.fy = K.fy_px, out.cx = K.cx_px, out.cy = K.cy_px;
    }
    return out;
  }
  const double len = (b - a).norm();
  if (!(len > 0)) return out;
  const Vec3 u = (b - a) / len;
  const Vec3 p = a - a.dot(u) * u;  // from the camera centre to the axis, across it
  const double dist = p.norm();
  if (!(dist > r * (1 + 1e-9))) return out;
  // Inward normals of the tangent planes: sin(beta) e1 -+ cos(beta) e2, e1 towards the axis,
  // e2 = u x e1, sin(beta) = r / dist.
  const Vec3 e1 = p / dist, e2 = u.cross(e1);
  const double sb = r / dist, cb = std::sqrt(1 - sb * sb);
  const Vec3 normals[2] = {sb * e1 - cb * e2, sb * e1 + cb * e2};
  // m . d >= 0 for d = ((uc - cx) / fx, (vc - cy) / fy, 1), times fx.
  for (const Vec3& m : normals) {
    out.add_plane(m.x(), m.y() * K.fx_px / K.fy_px,
                  K.fx_px * m.z() - m.x() * K.cx_px - m.y() * K.cy_px * K.fx_px / K.fy_px);
  }
  return out;
}

}  // namespace

TileGrid cull_into_tiles(const world::Forest& forest, const core::PinholeIntrinsics& K,
                         const core::Pose& T_world_camera, double range, bool skip_crowns, int T) {
  const int W = K.width_px, H = K.height_px;
  const int ntx = (W + T - 1) / T, nty = (H + T - 1) / T;
  const Mat3 Rt = T_world_camera.linear().transpose();
  const Vec3 o = T_world_camera.translation();
  const auto& prims = forest.primitives();
  constexpr double kNear = 0.01;

  // Inward normals of the four side planes of the view frustum, camera frame.
  const Vec3 planes[4] = {
      Vec3(K.fx_px, 0, K.cx_px).normalized(), Vec3(-K.fx_px, 0, W - K.cx_px).normalized(),
      Vec3(0, K.fy_px, K.cy_px).normalized(), Vec3(0, -K.fy_px, H - K.cy_px).normalized()};
  auto outside = [&](const Vec3& a, const Vec3& b, double r) {
    if (std::max(a.z(), b.z()) < -r) return true;
    for (const Vec3& n : planes) {
      if (std::max(n.dot(a), n.dot(b)) < -r) return true;
    }
    return false;
  };

  // Tangent of the widest ray of the image from the optical axis.
  const double max_dir_tan = std::hypot(std::max(K.cx_px, W - K.cx_px) / K.fx_px,
                                        std::max(K.cy_px, H - K.cy_px) / K.fy_px);

  TileGrid grid;
  grid.tile_px = T, grid.nx = ntx, grid.ny = nty;
  auto& tiles = grid.tiles;
  tiles.resize(static_cast<std::size_t>(ntx * nty));
  // Pixel (u, v) sees [u0, u1] x [v0, v1] only if its centre lies inside, so u in
  // [floor(u0), floor(u1)].
  // The image of a cylinder's part between end spheres whose images lie in the discs
  // (a, ra) and (b, rb) lies between the lines across a-b beyond them (plus half a pixel).
  struct Slab {
    bool set = false;
    double au = 0, av = 0, bu = 0, bv = 0, ra = 0, rb = 0;
    void add_to(Outline& out) const {
      const double len = std::hypot(bu - au, bv - av);
      if (!set || !(len > 1e-9)) return;
      const double ex = (bu - au) / len, ey = (bv - av) / len, at = au * ex + av * ey;
      out.add_plane(ex, ey, ra + 0.5 - at);          // (p - a) . e >= -ra
      out.add_plane(-ex, -ey, at + len + rb + 0.5);  // (p - a) . e <= len + rb
    }
  };
  std::vector<CameraPrimitive>& visible = grid.prims;
  auto add_bbox = [&](const CameraPrimitive& cp, Outline outline, float lb, double u0, double u1,
                      double v0, double v1, const Slab& slab) {
    if (!(u1 >= 0 && v1 >= 0 && u0 < W && v0 < H)) return;
    const auto lo_u = static_cast<std::int16_t>(std::floor(std::max(u0, 0.0)));
    const auto hi_u = static_cast<std::int16_t>(std::floor(std::min(u1, W - 0.5)));
    const auto lo_v = static_cast<std::int16_t>(std::floor(std::max(v0, 0.0)));
    const auto hi_v = static_cast<std::int16_t>(std::floor(std::min(v1, H - 0.5)));
    slab.add_to(outline);
    const auto slot = static_cast<std::uint32_t>(visible.size());
    visible.push_back(cp);
    grid.outlines.push_back(outline);
    for (int ty = lo_v / T; ty <= hi_v / T; ++ty) {
      for (int tx = lo_u / T; tx <= hi_u / T; ++tx) {
        tiles[static_cast<std::size_t>(ty * ntx + tx)].push_back(
            {slot, lb, lo_u, hi_u, lo_v, hi_v});
      }
    }
  };
  const double full = 1e9;
  for (const world::TreeBounds& tb : forest.tree_bounds()) {
    const double dxy = (tb.center_xy - o.head<2>()).norm() - tb.radius_xy_m;
    if (dxy > range) continue;
    const Vec3 a_c = Rt * (Vec3(tb.center_xy.x(), tb.center_xy.y(), tb.z_min_m) - o);
    const Vec3 b_c = Rt * (Vec3(tb.center_xy.x(), tb.center_xy.y(), tb.z_max_m) - o);
    if (outside(a_c, b_c, tb.radius_xy_m)) continue;
    for (std::uint32_t k = tb.first; k < tb.first + tb.count; ++k) {
      const Primitive& p = prims[k];
      if (skip_crowns && p.crown) continue;
      const CameraPrimitive cp(
          k, p, o, 0.8 + 0.4 * core::hash_to_unit(core::mix64(forest.trees()[p.tree].stem.id)));
      if (cp.never_hit()) continue;  // e.g. the camera is inside it
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      double r = 0;
      if (p.shape == Primitive::Shape::kCylinder) {
        a = Rt * (p.cylinder.a - o), b = Rt * (p.cylinder.b - o), r = p.cylinder.radius_m;
      } else {
        a = b = Rt * (p.sphere.center - o), r = p.sphere.radius_m;
      }
      if (outside(a, b, r)) continue;
      const Outline outline = outline_of(a, b, r, p.shape == Primitive::Shape::kSphere, K);
      // Distance from the camera to the capsule around the primitive.
      const Vec3 ab = b - a;
      const double l2 = ab.squaredNorm();
      const double s = l2 > 0 ? std::clamp(-a.dot(ab) / l2, 0.0, 1.0) : 0.0;
      const double lb = std::max(0.0, (a + s * ab).norm() - r);
      if (lb > range) continue;
      // Clip the axis to z >= near + r. The part cut off has surface points only up to
      // z_cut = (its highest axis z) + r; it is unseen when z_cut <= 0 or when even its
      // nearest point to the optical axis projects outside the image from there.
      const double zc = kNear + r;
      bool loose = false;  // part of it is cut off but may be seen
      double cu0 = -full, cu1 = full, cv0 = -full, cv1 = full;  // the cut part's image
      if (std::min(a.z(), b.z()) < zc) {
        const bool a_low = a.z() <= b.z();
        const Vec3 lo_end = a_low ? a : b, hi_end = a_low ? b : a;
        const Vec3 cut =
            hi_end.z() > zc
                ? lo_end + (hi_end - lo_end) * ((zc - lo_end.z()) / (hi_end.z() - lo_end.z()))
                : hi_end;
        const core::Vec2 p0 = lo_end.head<2>(), p1 = cut.head<2>();
        const double l = (p1 - p0).squaredNorm();
        const double s2 = l > 0 ? std::clamp(-p0.dot(p1 - p0) / l, 0.0, 1.0) : 0.0;
        const double lateral = (p0 + s2 * (p1 - p0)).norm() - r;
        const double z_cut = cut.z() + r;
        const bool cut_unseen = z_cut <= 0 || (lateral > 0 && lateral > max_dir_tan * z_cut);
        // Bounds of the cut part's image: its points have z in (0, z_cut], so a side of the
        // optical axis it keeps to (x >= x_lo > 0, say) bounds u from one side.
        if (!cut_unseen) {
          const double x_lo = std::min(lo_end.x(), cut.x()) - r,
                       x_hi = std::max(lo_end.x(), cut.x()) + r;
          const double y_lo = std::min(lo_end.y(), cut.y()) - r,
                       y_hi = std::max(lo_end.y(), cut.y()) + r;
          if (x_lo > 0) cu0 = K.cx_px + K.fx_px * x_lo / z_cut;
          if (x_hi < 0) cu1 = K.cx_px + K.fx_px * x_hi / z_cut;
          if (y_lo > 0) cv0 = K.cy_px + K.fy_px * y_lo / z_cut;
          if (y_hi < 0) cv1 = K.cy_px + K.fy_px * y_hi / z_cut;
        }
        if (hi_end.z() <= zc) {  // all of it is cut
          if (!cut_unseen)
            add_bbox(cp, outline, static_cast<float>(lb), cu0, cu1, cv0, cv1, Slab{});
          continue;
        }
        (a_low ? a : b) = cut;
        loose = !cut_unseen;
      }
      // The image of the rest lies in the union of its end spheres' images.
      double u0 = full, u1 = -full, v0 = full, v1 = -full;
      double cu[2], cv_[2], half[2];
      int end = 0;
      for (const Vec3* e : {&a, &b}) {
        double lu, hu, lv, hv;
        sphere_extent(e->x(), e->z(), r, K.fx_px, K.cx_px, lu, hu);
        sphere_extent(e->y(), e->z(), r, K.fy_px, K.cy_px, lv, hv);
        u0 = std::min(u0, lu), u1 = std::max(u1, hu), v0 = std::min(v0, lv), v1 = std::max(v1, hv);
        cu[end] = 0.5 * (lu + hu), cv_[end] = 0.5 * (lv + hv),
        half[end] = 0.5 * std::hypot(hu - lu, hv - lv);
        ++end;
      }
      if (loose) {  // with the cut part, whose bounds have no hull
        add_bbox(cp, outline, static_cast<float>(lb), std::min(u0, cu0), std::max(u1, cu1),
                 std::min(v0, cv0), std::max(v1, cv1), Slab{});
      } else {
        add_bbox(cp, outline, static_cast<float>(lb), u0, u1, v0, v1,
                 Slab{p.shape == Primitive::Shape::kCylinder, cu[0], cv_[0], cu[1], cv_[1], half[0],
                      half[1]});
      }
    }
  }
  for (auto& t : tiles) {
    std::sort(t.begin(), t.end(), [](const Candidate& x, const Candidate& y) {
      return x.lower_bound_m < y.lower_bound_m;
    });
  }

  return grid;
}

}  // namespace thicket::render::detail
