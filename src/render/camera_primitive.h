// A primitive as one camera sees it: the terms of its ray intersection that depend only on
// the camera centre are computed once per frame, and the rest per ray with the arithmetic of
// world::intersect (Haines, "Essential ray tracing algorithms", 1989), so that depth is the
// ray cast's.
#pragma once

#include <cmath>
#include <cstdint>

#include "thicket/world/forest.h"

namespace thicket::render::detail {

struct CameraPrimitive {
  std::uint32_t prim = 0;  // index into Forest::primitives()
  bool sphere = false;
  world::ObstacleKind kind = world::ObstacleKind::kTrunk;
  double tint = 1;  // the tree's brightness factor
  // Cylinder: unit axis, length, camera centre along the axis from end a and its part
  // across the axis, and |across|^2 - r^2. Sphere: centre to camera, |that|^2 - r^2, r.
  core::Vec3 axis = core::Vec3::Zero(), rel = core::Vec3::Zero();
  double len = 0, along = 0, c = 0, radius = 0;
  bool degenerate = false;  // a cylinder of zero length (never hit)

  CameraPrimitive(std::uint32_t index, const world::Primitive& p, const core::Vec3& origin,
                  double tint_factor)
      : prim(index),
        sphere(p.shape == world::Primitive::Shape::kSphere),
        kind(p.kind),
        tint(tint_factor) {
    if (sphere) {
      rel = origin - p.sphere.center;
      c = rel.squaredNorm() - p.sphere.radius_m * p.sphere.radius_m;
      radius = p.sphere.radius_m;
      return;
    }
    const core::Vec3 ab = p.cylinder.b - p.cylinder.a;
    len = ab.norm();
    degenerate = !(len > 0);
    if (degenerate) return;
    axis = ab / len;
    const core::Vec3 oc = origin - p.cylinder.a;
    along = oc.dot(axis);
    rel = oc - along * axis;
    c = rel.squaredNorm() - p.cylinder.radius_m * p.cylinder.radius_m;
  }

  // No ray from the camera centre meets it: hit() is false for every direction (a ray that
  // starts inside a solid reports no hit).
  bool never_hit() const {
    if (sphere) return c < 0;
    return degenerate || (c < 0 && along > 0 && along < len);
  }

  // First entry of the unit ray d from the camera centre within (0, t_max): sets t (and
  // whether it is a cap of the cylinder) and returns true.
  bool hit(const core::Vec3& d, double t_max, double& t, bool& cap) const {
    if (sphere) {
      const double b = rel.dot(d);
      if (c < 0) return false;  // inside
      const double disc = b * b - c;
      if (disc < 0) return false;
      const double ts = -b - std::sqrt(disc);
      if (ts <= 0 || ts >= t_max) return false;
      t = ts, cap = false;
      return true;
    }
    if (degenerate) return false;
    const double d_u = d.dot(axis);
    const core::Vec3 d_perp = d - d_u * axis;
    double t0 = -INFINITY, t1 = INFINITY;
    const double a = d_perp.squaredNorm();
    if (a < 1e-14) {
      if (c > 0) return false;  // parallel to the axis, outside
    } else {
      const double b = rel.dot(d_perp);
      const double disc = b * b - a * c;
      if (disc < 0) return false;
      const double sq = std::sqrt(disc);
      t0 = (-b - sq) / a;
      t1 = (-b + sq) / a;
    }
    double s0 = -INFINITY, s1 = INFINITY;
    if (std::abs(d_u) < 1e-14) {
      if (along < 0 || along > len) return false;
    } else {
      s0 = (0 - along) / d_u;
      s1 = (len - along) / d_u;
      if (s0 > s1) std::swap(s0, s1);
    }
    const double enter = std::max(t0, s0);
    const double leave = std::min(t1, s1);
    if (enter > leave || enter <= 0 || enter >= t_max) return false;
    t = enter, cap = enter == s0 && s0 > t0;
    return true;
  }

  // Outward unit normal where the ray d meets the surface at t (as hit() found it).
  core::Vec3 normal(const core::Vec3& d, double t, bool cap) const {
    if (sphere) return (rel + t * d) / radius;
    const double d_u = d.dot(axis);
    if (cap) return d_u > 0 ? core::Vec3(-axis) : axis;
    return (rel + t * (d - d_u * axis)).normalized();
  }
};

}  // namespace thicket::render::detail
