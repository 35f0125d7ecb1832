// Geometric primitives of the forest and their exact ray and distance queries.
// Ray / cylinder and ray / sphere intersection as in Haines, "Essential ray tracing
// algorithms" (Glassner, An Introduction to Ray Tracing, 1989), ch. 2.
#pragma once

#include <cstdint>
#include <optional>

#include "thicket/core/geometry.h"

namespace thicket::world {

using core::Ray;
using core::Vec2;
using core::Vec3;

enum class ObstacleKind : std::uint8_t { kTrunk = 0, kBranch = 1, kFoliage = 2, kGround = 3 };
const char* kind_name(ObstacleKind kind);

// A finite solid cylinder between centres a and b (capped ends).
struct Cylinder {
  Vec3 a = Vec3::Zero();
  Vec3 b = Vec3::Zero();
  double radius_m = 0;
};

// A solid sphere.
struct Sphere {
  Vec3 center = Vec3::Zero();
  double radius_m = 0;
};

struct SurfaceHit {
  double t = 0;                 // distance along the unit ray
  Vec3 normal = Vec3::UnitZ();  // outward unit normal at the hit
};

// First entry of the ray into the solid within (t_min, t_max); a ray starting inside the
// solid reports no hit.
std::optional<SurfaceHit> intersect(const Ray& ray, const Cylinder& c, double t_min, double t_max);
std::optional<SurfaceHit> intersect(const Ray& ray, const Sphere& s, double t_min, double t_max);

// Signed distance from p to the surface (negative inside), exact for both shapes.
double signed_distance(const Vec3& p, const Cylinder& c);
double signed_distance(const Vec3& p, const Sphere& s);

// Axis-aligned bounds in the ground plane: min x, min y, max x, max y.
struct Bounds2 {
  double min_x, min_y, max_x, max_y;
};
Bounds2 bounds(const Cylinder& c);
Bounds2 bounds(const Sphere& s);

}  // namespace thicket::world
