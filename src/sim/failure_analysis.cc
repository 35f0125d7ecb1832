#include "thicket/sim/failure_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "thicket/core/config.h"

namespace thicket::sim {

using core::Vec3;

const char* failure_name(FailureKind kind) {
  switch (kind) {
    case FailureKind::kLargeTree:
      return "large_tree";
    case FailureKind::kThinTree:
      return "thin_tree";
    case FailureKind::kFoliage:
      return "foliage";
    case FailureKind::kNarrowFov:
      return "narrow_fov";
    case FailureKind::kLost:
      return "lost";
  }
  return "unknown";
}

void describe(core::ConfigSchema& s, const std::string& p, FailureOptions& o) {
  s.add(p + ".view_window_s", &o.view_window_s, "s",
        "a collision is narrow_fov when the point hit was not in the front camera's view in "
        "this long before")
      .min(0, true)
      .max(60);
  s.add(p + ".view_range_m", &o.view_range_m, "m",
        "farther from the front camera does not count as in view")
      .min(0, true);
  s.add(p + ".large_dbh_m", &o.large_dbh_m, "m",
        "trunks at least this thick are large trees (keep equal to sim.encounters.large_dbh_m)")
      .min(0);
}

void ViewHistory::record(double t_s, const core::Pose& T_world_camera) {
  if (!views_.empty() && t_s < views_.back().t_s) views_.clear();
  views_.push_back({t_s, T_world_camera});
  while (views_.front().t_s < t_s - keep_s_) views_.pop_front();
}

namespace {

// Nearest point of the primitive's surface (or, for a point inside, its nearest boundary
// point along the radial direction) to p.
Vec3 closest_point(const world::Primitive& prim, const Vec3& p) {
  if (prim.shape == world::Primitive::Shape::kSphere) {
    const Vec3 d = p - prim.sphere.center;
    const double n = d.norm();
    const Vec3 u = n > 0 ? Vec3(d / n) : Vec3::UnitZ();
    return prim.sphere.center + prim.sphere.radius_m * u;
  }
  const auto& c = prim.cylinder;
  const Vec3 axis = c.b - c.a;
  const double length = axis.norm();
  const Vec3 d = length > 0 ? Vec3(axis / length) : Vec3::UnitZ();
  const double along = (p - c.a).dot(d);
  const Vec3 foot = c.a + std::clamp(along, 0.0, length) * d;
  const Vec3 radial = (p - c.a) - along * d;
  const double r = radial.norm();
  if (along >= 0 && along <= length) {
    // Beside the cylinder (or inside): the lateral surface.
    const Vec3 u = r > 0 ? Vec3(radial / r) : d.unitOrthogonal();
    return foot + c.radius_m * u;
  }
  // Beyond a cap: the nearest point of the cap's disc.
  return foot + (r > c.radius_m ? Vec3(radial * (c.radius_m / r)) : radial);
}

}  // namespace

Vec3 contact_point(const world::Forest& forest, const world::Contact& contact,
                   const Vec3& center_world) {
  const auto& prims = forest.primitives();
  const auto& trees = forest.trees();
  double best = std::numeric_limits<double>::infinity();
  bool best_kind = false;  // the best so far is of the contact's kind
  Vec3 point = center_world;
  auto consider = [&](const world::Primitive& prim) {
    if (trees[prim.tree].stem.id != contact.obstacle_id) return;
    const bool kind = prim.kind == contact.kind;
    const double d = world::signed_distance(center_world, prim);
    if ((kind && !best_kind) || (kind == best_kind && d < best)) {
      best = d;
      best_kind = kind;
      point = closest_point(prim, center_world);
    }
  };
  for (const std::uint32_t i : forest.primitives_near(center_world.head<2>(), 2.0)) {
    consider(prims[i]);
  }
  if (std::isinf(best)) {
    for (const auto& prim : prims) consider(prim);
  }
  return point;
}

bool in_view(const world::Forest& forest, const core::PinholeCamera& camera,
             const core::Pose& T_world_camera, const Vec3& p_world, std::uint64_t obstacle_id,
             double range_m, const world::RayFilter& occluders) {
  constexpr double kSurfaceTolM = 0.05;
  const Vec3 p_camera = T_world_camera.inverse() * p_world;
  if (!(p_camera.z() > 0)) return false;
  const auto uv = camera.project(p_camera);
  if (!uv || !camera.in_image(*uv)) return false;
  const Vec3 origin = T_world_camera.translation();
  const double dist = (p_world - origin).norm();
  if (dist > range_m) return false;
  const core::Ray ray{origin, (p_world - origin) / dist};
  const auto hit = forest.ray_cast(ray, dist + kSurfaceTolM, occluders);
  return !hit || hit->distance_m >= dist - kSurfaceTolM || hit->obstacle_id == obstacle_id;
}

FailureKind classify_failure(const world::Forest& forest, const core::PinholeCamera& front,
                             const ViewHistory& history, const world::Contact& contact,
                             const Vec3& p_world, double t_s, const FailureOptions& opts,
                             const world::RayFilter& occluders) {
  const Vec3 p_hit = contact_point(forest, contact, p_world);
  bool seen = false;
  for (const auto& v : history.views()) {
    if (v.t_s < t_s - opts.view_window_s || v.t_s > t_s) continue;
    if (in_view(forest, front, v.T_world_camera, p_hit, contact.obstacle_id, opts.view_range_m,
                occluders)) {
      seen = true;
      break;
    }
  }
  if (!seen) return FailureKind::kNarrowFov;
  if (contact.kind == world::ObstacleKind::kBranch ||
      contact.kind == world::ObstacleKind::kFoliage) {
    return FailureKind::kFoliage;
  }
  double dbh_m = 0;
  for (const auto& t : forest.trees()) {
    if (t.stem.id == contact.obstacle_id) dbh_m = t.stem.dbh_m;
  }
  return dbh_m >= opts.large_dbh_m ? FailureKind::kLargeTree : FailureKind::kThinTree;
}

}  // namespace thicket::sim
