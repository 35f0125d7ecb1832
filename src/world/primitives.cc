#include "thicket/world/primitives.h"

#include <algorithm>
#include <cmath>

namespace thicket::world {

const char* kind_name(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::kTrunk:
      return "trunk";
    case ObstacleKind::kBranch:
      return "branch";
    case ObstacleKind::kFoliage:
      return "foliage";
    case ObstacleKind::kGround:
      return "ground";
  }
  return "?";
}

std::optional<SurfaceHit> intersect(const Ray& ray, const Cylinder& c, double t_min, double t_max) {
  const Vec3 axis = c.b - c.a;
  const double len = axis.norm();
  if (len <= 0) return std::nullopt;
  const Vec3 u = axis / len;
  const Vec3 oc = ray.origin - c.a;
  const double d_u = ray.direction.dot(u);
  const double o_u = oc.dot(u);
  const Vec3 d_perp = ray.direction - d_u * u;
  const Vec3 o_perp = oc - o_u * u;
  const double r2 = c.radius_m * c.radius_m;

  // Interval of t inside the infinite cylinder.
  double t0 = -INFINITY, t1 = INFINITY;
  const double a = d_perp.squaredNorm();
  const double cc = o_perp.squaredNorm() - r2;
  if (a < 1e-14) {
    if (cc > 0) return std::nullopt;  // parallel to the axis, outside
  } else {
    const double b = o_perp.dot(d_perp);
    const double disc = b * b - a * cc;
    if (disc < 0) return std::nullopt;
    const double sq = std::sqrt(disc);
    t0 = (-b - sq) / a;
    t1 = (-b + sq) / a;
  }
  // Interval of t between the cap planes.
  double s0 = -INFINITY, s1 = INFINITY;
  if (std::abs(d_u) < 1e-14) {
    if (o_u < 0 || o_u > len) return std::nullopt;
  } else {
    s0 = (0 - o_u) / d_u;
    s1 = (len - o_u) / d_u;
    if (s0 > s1) std::swap(s0, s1);
  }
  const double enter = std::max(t0, s0);
  const double leave = std::min(t1, s1);
  if (enter > leave || enter <= t_min || enter >= t_max) return std::nullopt;
  SurfaceHit hit;
  hit.t = enter;
  if (enter == s0 && s0 > t0) {
    hit.normal = d_u > 0 ? Vec3(-u) : u;  // cap
  } else {
    const Vec3 q = o_perp + enter * d_perp;
    hit.normal = q.normalized();
  }
  return hit;
}

std::optional<SurfaceHit> intersect(const Ray& ray, const Sphere& s, double t_min, double t_max) {
  const Vec3 oc = ray.origin - s.center;
  const double b = oc.dot(ray.direction);
  const double c = oc.squaredNorm() - s.radius_m * s.radius_m;
  if (c < 0) return std::nullopt;  // inside
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t <= t_min || t >= t_max) return std::nullopt;
  return SurfaceHit{t, (oc + t * ray.direction) / s.radius_m};
}

double signed_distance(const Vec3& p, const Cylinder& c) {
  const Vec3 axis = c.b - c.a;
  const double len = axis.norm();
  const Vec3 u = axis / len;
  const Vec3 ap = p - c.a;
  const double along = ap.dot(u);
  const double radial = (ap - along * u).norm();
  // Distance in the (radial, along) half plane to the rectangle [0, r] x [0, len].
  const double dr = radial - c.radius_m;
  const double da = std::max(-along, along - len);
  if (dr <= 0 && da <= 0) return std::max(dr, da);
  return std::hypot(std::max(dr, 0.0), std::max(da, 0.0));
}

double signed_distance(const Vec3& p, const Sphere& s) {
  return (p - s.center).norm() - s.radius_m;
}

Bounds2 bounds(const Cylinder& c) {
  // Exact xy extent of a capped cylinder: the caps are discs of radius r tilted with the axis.
  const Vec3 axis = (c.b - c.a).normalized();
  const double ex = c.radius_m * std::sqrt(std::max(0.0, 1 - axis.x() * axis.x()));
  const double ey = c.radius_m * std::sqrt(std::max(0.0, 1 - axis.y() * axis.y()));
  return {std::min(c.a.x(), c.b.x()) - ex, std::min(c.a.y(), c.b.y()) - ey,
          std::max(c.a.x(), c.b.x()) + ex, std::max(c.a.y(), c.b.y()) + ey};
}

Bounds2 bounds(const Sphere& s) {
  return {s.center.x() - s.radius_m, s.center.y() - s.radius_m, s.center.x() + s.radius_m,
          s.center.y() + s.radius_m};
}

}  // namespace thicket::world
