// A forest: trees on the ground, with a uniform-grid spatial index (Amanatides and Woo,
// "A fast voxel traversal algorithm for ray tracing", Eurographics 1987, in the ground plane)
// that answers ray casts, nearest-obstacle distances and sphere collisions. Immutable once
// built, so queries are safe from many threads. Brute-force twins exist for tests.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "thicket/world/ground.h"
#include "thicket/world/tree.h"

namespace thicket::world {

constexpr std::uint64_t kGroundId = std::numeric_limits<std::uint64_t>::max();

// One solid of the forest, flattened for the index and the renderer.
struct Primitive {
  enum class Shape : std::uint8_t { kCylinder, kSphere };
  Shape shape = Shape::kCylinder;
  ObstacleKind kind = ObstacleKind::kTrunk;
  bool crown = false;      // crown foliage (hidden by RayFilter::skip_crowns)
  std::uint32_t tree = 0;  // index into trees()
  Cylinder cylinder;       // when shape == kCylinder
  Sphere sphere;           // when shape == kSphere
  double z_min_m = 0, z_max_m = 0;
};

std::optional<SurfaceHit> intersect(const Ray& ray, const Primitive& p, double t_min, double t_max);
double signed_distance(const Vec3& p, const Primitive& prim);

// The primitives of one tree (contiguous in Forest::primitives()) and their bounds.
struct TreeBounds {
  std::uint32_t first = 0, count = 0;
  Vec2 center_xy = Vec2::Zero();  // bounding circle in the ground plane
  double radius_xy_m = 0;
  double z_min_m = 0, z_max_m = 0;
};

struct RayFilter {
  bool skip_crowns = false;  // bare trees (winter): crown foliage is not hit
  bool skip_ground = false;  // obstacles only
};

struct RayHit {
  double distance_m = 0;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  std::uint64_t obstacle_id = kGroundId;  // the tree's stem id, or kGroundId
  ObstacleKind kind = ObstacleKind::kGround;
  std::int32_t primitive = -1;  // index into primitives(), -1 for the ground
};

struct NearestObstacle {
  double distance_m = std::numeric_limits<double>::infinity();  // to the surface; < 0 inside
  std::uint64_t obstacle_id = kGroundId;
  ObstacleKind kind = ObstacleKind::kGround;
};

struct Contact {
  std::uint64_t obstacle_id = 0;
  ObstacleKind kind = ObstacleKind::kTrunk;
  double penetration_m = 0;
};

class Forest {
 public:
  Forest(std::vector<Tree> trees, Ground ground, double cell_m = 2.0);

  // Nearest hit within (0, max_range_m), or nullopt (sky).
  std::optional<RayHit> ray_cast(const Ray& ray, double max_range_m,
                                 const RayFilter& filter = {}) const;
  // Nearest obstacle surface (trees only) within search_radius_m of p (infinite when none).
  NearestObstacle nearest(const Vec3& p, double search_radius_m) const;
  // The deepest obstacle (tree part) the sphere overlaps, or nullopt when it is free.
  std::optional<Contact> sphere_collision(const Vec3& center, double radius_m) const;

  // Brute-force twins (every primitive), for tests.
  std::optional<RayHit> ray_cast_brute(const Ray& ray, double max_range_m,
                                       const RayFilter& filter = {}) const;
  NearestObstacle nearest_brute(const Vec3& p) const;
  std::optional<Contact> sphere_collision_brute(const Vec3& center, double radius_m) const;

  // Indices of primitives whose ground-plane bounds meet the disc (c, r); may repeat none.
  std::vector<std::uint32_t> primitives_near(const Vec2& c, double r) const;

  const std::vector<Tree>& trees() const { return trees_; }
  const std::vector<Primitive>& primitives() const { return primitives_; }
  const std::vector<TreeBounds>& tree_bounds() const { return tree_bounds_; }
  const Ground& ground() const { return ground_; }
  double max_height_m() const { return max_z_; }

 private:
  struct Cell {
    std::uint32_t begin = 0, end = 0;  // range in cell_items_
    double z_max = -1e300;
  };
  const Cell* cell(long ix, long iy) const;
  RayHit make_hit(const Ray& ray, double t, const Vec3& normal, std::int32_t prim) const;
  std::optional<RayHit> ground_hit(const Ray& ray, double max_range_m) const;

  std::vector<Tree> trees_;
  Ground ground_;
  std::vector<Primitive> primitives_;
  std::vector<TreeBounds> tree_bounds_;
  double cell_m_;
  double origin_x_ = 0, origin_y_ = 0;
  long nx_ = 0, ny_ = 0;
  std::vector<Cell> cells_;
  std::vector<std::uint32_t> cell_items_;
  double max_z_ = 0;
};

}  // namespace thicket::world
