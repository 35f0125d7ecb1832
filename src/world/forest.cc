#include "thicket/world/forest.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "thicket/core/errors.h"

namespace thicket::world {
namespace {
constexpr double kMaxIndexCells = 2.5e7;  // 400 MB of cells
}  // namespace

std::optional<SurfaceHit> intersect(const Ray& ray, const Primitive& p, double t_min,
                                    double t_max) {
  return p.shape == Primitive::Shape::kCylinder ? intersect(ray, p.cylinder, t_min, t_max)
                                                : intersect(ray, p.sphere, t_min, t_max);
}

double signed_distance(const Vec3& q, const Primitive& p) {
  return p.shape == Primitive::Shape::kCylinder ? signed_distance(q, p.cylinder)
                                                : signed_distance(q, p.sphere);
}

namespace {

Bounds2 bounds_of(const Primitive& p) {
  return p.shape == Primitive::Shape::kCylinder ? bounds(p.cylinder) : bounds(p.sphere);
}

bool passes(const Primitive& p, const RayFilter& f) { return !(f.skip_crowns && p.crown); }

}  // namespace

Forest::Forest(std::vector<Tree> trees, Ground ground, double cell_m)
    : trees_(std::move(trees)), ground_(std::move(ground)), cell_m_(cell_m) {
  for (std::uint32_t i = 0; i < trees_.size(); ++i) {
    const Tree& t = trees_[i];
    const auto first = static_cast<std::uint32_t>(primitives_.size());
    auto add_cyl = [&](const Cylinder& c, ObstacleKind kind) {
      Primitive p;
      p.shape = Primitive::Shape::kCylinder;
      p.kind = kind;
      p.tree = i;
      p.cylinder = c;
      p.z_min_m = std::min(c.a.z(), c.b.z()) - c.radius_m;
      p.z_max_m = std::max(c.a.z(), c.b.z()) + c.radius_m;
      primitives_.push_back(p);
    };
    add_cyl(t.trunk, t.undergrowth ? ObstacleKind::kBranch : ObstacleKind::kTrunk);
    for (const auto& b : t.branches) add_cyl(b, ObstacleKind::kBranch);
    for (const auto& f : t.foliage) {
      Primitive p;
      p.shape = Primitive::Shape::kSphere;
      p.kind = ObstacleKind::kFoliage;
      p.crown = f.crown;
      p.tree = i;
      p.sphere = f.sphere;
      p.z_min_m = f.sphere.center.z() - f.sphere.radius_m;
      p.z_max_m = f.sphere.center.z() + f.sphere.radius_m;
      primitives_.push_back(p);
    }
    TreeBounds tb;
    tb.first = first;
    tb.count = static_cast<std::uint32_t>(primitives_.size()) - first;
    tb.center_xy = t.stem.xy_m;
    tb.z_min_m = INFINITY, tb.z_max_m = -INFINITY;
    for (std::uint32_t k = first; k < primitives_.size(); ++k) {
      const Bounds2 b = bounds_of(primitives_[k]);
      const double dx =
          std::max(std::abs(b.min_x - tb.center_xy.x()), std::abs(b.max_x - tb.center_xy.x()));
      const double dy =
          std::max(std::abs(b.min_y - tb.center_xy.y()), std::abs(b.max_y - tb.center_xy.y()));
      tb.radius_xy_m = std::max(tb.radius_xy_m, std::hypot(dx, dy));
      tb.z_min_m = std::min(tb.z_min_m, primitives_[k].z_min_m);
      tb.z_max_m = std::max(tb.z_max_m, primitives_[k].z_max_m);
    }
    tree_bounds_.push_back(tb);
  }
  if (primitives_.empty()) return;
  double min_x = INFINITY, min_y = INFINITY, max_x = -INFINITY, max_y = -INFINITY;
  std::vector<Bounds2> bb(primitives_.size());
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    bb[i] = bounds_of(primitives_[i]);
    min_x = std::min(min_x, bb[i].min_x), min_y = std::min(min_y, bb[i].min_y);
    max_x = std::max(max_x, bb[i].max_x), max_y = std::max(max_y, bb[i].max_y);
    max_z_ = std::max(max_z_, primitives_[i].z_max_m);
  }
  origin_x_ = min_x, origin_y_ = min_y;
  // The index is a dense grid over the forest's extent: refuse one too spread out for memory.
  const double cells = std::max(1.0, std::ceil((max_x - min_x) / cell_m_)) *
                       std::max(1.0, std::ceil((max_y - min_y) / cell_m_));
  if (!(cells <= kMaxIndexCells)) {
    std::ostringstream os;
    os << "the forest spans " << max_x - min_x << " x " << max_y - min_y << " m: more than "
       << kMaxIndexCells << " index cells of " << cell_m_
       << " m (at most about 100 km^2 at 2 m); split it into smaller forests";
    throw core::InputError(os.str());
  }
  nx_ = std::max(1L, static_cast<long>(std::ceil((max_x - min_x) / cell_m_)));
  ny_ = std::max(1L, static_cast<long>(std::ceil((max_y - min_y) / cell_m_)));
  // Two passes: count, then fill (compressed rows).
  std::vector<std::uint32_t> count(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  auto for_cells = [&](const Bounds2& b, auto&& fn) {
    const long x0 = std::clamp(static_cast<long>((b.min_x - origin_x_) / cell_m_), 0L, nx_ - 1);
    const long x1 = std::clamp(static_cast<long>((b.max_x - origin_x_) / cell_m_), 0L, nx_ - 1);
    const long y0 = std::clamp(static_cast<long>((b.min_y - origin_y_) / cell_m_), 0L, ny_ - 1);
    const long y1 = std::clamp(static_cast<long>((b.max_y - origin_y_) / cell_m_), 0L, ny_ - 1);
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x) fn(static_cast<std::size_t>(y * nx_ + x));
  };
  for (std::size_t i = 0; i < primitives_.size(); ++i)
    for_cells(bb[i], [&](std::size_t c) { ++count[c]; });
  cells_.resize(static_cast<std::size_t>(nx_ * ny_));
  std::uint32_t total = 0;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    cells_[c].begin = cells_[c].end = total;
    total += count[c];
  }
  cell_items_.resize(total);
  for (std::uint32_t i = 0; i < primitives_.size(); ++i) {
    for_cells(bb[i], [&](std::size_t c) {
      cell_items_[cells_[c].end++] = i;
      cells_[c].z_max = std::max(cells_[c].z_max, primitives_[i].z_max_m);
    });
  }
}

const Forest::Cell* Forest::cell(long ix, long iy) const {
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return nullptr;
  return &cells_[static_cast<std::size_t>(iy * nx_ + ix)];
}

RayHit Forest::make_hit(const Ray& ray, double t, const Vec3& normal, std::int32_t prim) const {
  RayHit h;
  h.distance_m = t;
  h.point = ray.at(t);
  h.normal = normal;
  h.primitive = prim;
  if (prim >= 0) {
    const Primitive& p = primitives_[static_cast<std::size_t>(prim)];
    h.kind = p.kind;
    h.obstacle_id = trees_[p.tree].stem.id;
  }
  return h;
}

std::optional<RayHit> Forest::ground_hit(const Ray& ray, double max_range_m) const {
  auto g = ground_.intersect(ray, max_range_m);
  if (!g) return std::nullopt;
  return make_hit(ray, g->t, g->normal, -1);
}

std::optional<RayHit> Forest::ray_cast(const Ray& ray, double max_range_m,
                                       const RayFilter& filter) const {
  std::optional<RayHit> best;
  if (!filter.skip_ground) best = ground_hit(ray, max_range_m);
  double t_best = best ? best->distance_m : max_range_m;
  if (cells_.empty()) return best;

  // Clip the ray to the grid's rectangle in the ground plane.
  const double ox = ray.origin.x() - origin_x_, oy = ray.origin.y() - origin_y_;
  const double dx = ray.direction.x(), dy = ray.direction.y();
  const double w = nx_ * cell_m_, hgt = ny_ * cell_m_;
  double t_enter = 0, t_exit = t_best;
  auto slab = [&](double o, double d, double size) {
    if (std::abs(d) < 1e-15) return o >= 0 && o <= size;
    double a = (0 - o) / d, b = (size - o) / d;
    if (a > b) std::swap(a, b);
    t_enter = std::max(t_enter, a), t_exit = std::min(t_exit, b);
    return t_enter <= t_exit;
  };
  if (!slab(ox, dx, w) || !slab(oy, dy, hgt)) return best;

  // Voxel traversal in the ground plane.
  const double px = ox + t_enter * dx, py = oy + t_enter * dy;
  long ix = std::clamp(static_cast<long>(px / cell_m_), 0L, nx_ - 1);
  long iy = std::clamp(static_cast<long>(py / cell_m_), 0L, ny_ - 1);
  const long step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double inf = INFINITY;
  const double delta_x = std::abs(dx) > 1e-15 ? cell_m_ / std::abs(dx) : inf;
  const double delta_y = std::abs(dy) > 1e-15 ? cell_m_ / std::abs(dy) : inf;
  double next_x = std::abs(dx) > 1e-15 ? ((ix + (dx > 0 ? 1 : 0)) * cell_m_ - ox) / dx : inf;
  double next_y = std::abs(dy) > 1e-15 ? ((iy + (dy > 0 ? 1 : 0)) * cell_m_ - oy) / dy : inf;
  double t_cell_in = t_enter;
  std::int32_t best_prim = -1;
  SurfaceHit best_surface;
  for (;;) {
    const double t_cell_out = std::min({next_x, next_y, t_exit});
    const Cell* c = cell(ix, iy);
    if (!c) break;
    // Skip cells whose tallest primitive lies below the ray over the cell.
    const double z_low = std::min(ray.origin.z() + t_cell_in * ray.direction.z(),
                                  ray.origin.z() + t_cell_out * ray.direction.z());
    if (z_low <= c->z_max) {
      for (std::uint32_t k = c->begin; k < c->end; ++k) {
        const std::uint32_t idx = cell_items_[k];
        const Primitive& p = primitives_[idx];
        if (!passes(p, filter)) continue;
        if (auto hit = intersect(ray, p, 0.0, t_best)) {
          t_best = hit->t;
          best_prim = static_cast<std::int32_t>(idx);
          best_surface = *hit;
        }
      }
    }
    if (t_best <= t_cell_out || t_cell_out >= t_exit) break;
    t_cell_in = t_cell_out;
    if (next_x < next_y) {
      ix += step_x;
      next_x += delta_x;
    } else {
      iy += step_y;
      next_y += delta_y;
    }
  }
  if (best_prim >= 0) return make_hit(ray, t_best, best_surface.normal, best_prim);
  return best;
}

std::optional<RayHit> Forest::ray_cast_brute(const Ray& ray, double max_range_m,
                                             const RayFilter& filter) const {
  std::optional<RayHit> best;
  if (!filter.skip_ground) best = ground_hit(ray, max_range_m);
  double t_best = best ? best->distance_m : max_range_m;
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    if (!passes(primitives_[i], filter)) continue;
    if (auto hit = intersect(ray, primitives_[i], 0.0, t_best)) {
      t_best = hit->t;
      best = make_hit(ray, hit->t, hit->normal, static_cast<std::int32_t>(i));
    }
  }
  return best;
}

std::vector<std::uint32_t> Forest::primitives_near(const Vec2& c, double r) const {
  std::vector<std::uint32_t> out;
  if (cells_.empty()) return out;
  const long x0 = std::max(0L, static_cast<long>(std::floor((c.x() - r - origin_x_) / cell_m_)));
  const long x1 =
      std::min(nx_ - 1, static_cast<long>(std::floor((c.x() + r - origin_x_) / cell_m_)));
  const long y0 = std::max(0L, static_cast<long>(std::floor((c.y() - r - origin_y_) / cell_m_)));
  const long y1 =
      std::min(ny_ - 1, static_cast<long>(std::floor((c.y() + r - origin_y_) / cell_m_)));
  for (long y = y0; y <= y1; ++y) {
    for (long x = x0; x <= x1; ++x) {
      const Cell* cc = cell(x, y);
      out.insert(out.end(), cell_items_.begin() + cc->begin, cell_items_.begin() + cc->end);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

NearestObstacle Forest::nearest(const Vec3& p, double search_radius_m) const {
  NearestObstacle best;
  for (std::uint32_t i : primitives_near(p.head<2>(), search_radius_m)) {
    const double d = signed_distance(p, primitives_[i]);
    if (d < best.distance_m) {
      best = {d, trees_[primitives_[i].tree].stem.id, primitives_[i].kind};
    }
  }
  if (best.distance_m > search_radius_m) return NearestObstacle{};
  return best;
}

NearestObstacle Forest::nearest_brute(const Vec3& p) const {
  NearestObstacle best;
  for (const auto& prim : primitives_) {
    const double d = signed_distance(p, prim);
    if (d < best.distance_m) best = {d, trees_[prim.tree].stem.id, prim.kind};
  }
  return best;
}

std::optional<Contact> Forest::sphere_collision(const Vec3& center, double radius_m) const {
  std::optional<Contact> deepest;
  for (std::uint32_t i : primitives_near(center.head<2>(), radius_m)) {
    const double pen = radius_m - signed_distance(center, primitives_[i]);
    if (pen > 0 && (!deepest || pen > deepest->penetration_m)) {
      deepest = Contact{trees_[primitives_[i].tree].stem.id, primitives_[i].kind, pen};
    }
  }
  return deepest;
}

std::optional<Contact> Forest::sphere_collision_brute(const Vec3& center, double radius_m) const {
  std::optional<Contact> deepest;
  for (const auto& prim : primitives_) {
    const double pen = radius_m - signed_distance(center, prim);
    if (pen > 0 && (!deepest || pen > deepest->penetration_m)) {
      deepest = Contact{trees_[prim.tree].stem.id, prim.kind, pen};
    }
  }
  return deepest;
}

}  // namespace thicket::world
