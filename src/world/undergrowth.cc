#include "thicket/world/undergrowth.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "thicket/core/geometry.h"
#include "thicket/core/random.h"

namespace thicket::world {
namespace {

constexpr std::uint64_t kUndergrowthSalt = 0x243f6a8885a308d3ULL;
constexpr std::uint64_t kUndergrowthIdBit = 1ULL << 63;

bool clear_of_stems(const Vec2& xy, double radius_m, const std::vector<Stem>& stems) {
  for (const Stem& s : stems) {
    const double need = 0.5 * s.dbh_m + radius_m + kUndergrowthClearanceM;
    if ((s.xy_m - xy).squaredNorm() < need * need) return false;
  }
  return true;
}

}  // namespace

std::vector<Tree> grow_undergrowth(const Rect& area, const std::vector<Stem>& stems,
                                   const Ground& ground, const TreeShapeOptions& o,
                                   std::uint64_t seed) {
  std::vector<Tree> out;
  if (o.undergrowth_per_m2 <= 0 || area.area() <= 0) return out;
  const long i0 = static_cast<long>(std::floor(area.min_x / kUndergrowthTileM));
  const long i1 = static_cast<long>(std::floor(area.max_x / kUndergrowthTileM));
  const long j0 = static_cast<long>(std::floor(area.min_y / kUndergrowthTileM));
  const long j1 = static_cast<long>(std::floor(area.max_y / kUndergrowthTileM));
  // The stems near each tile, so that the clearance test looks at a few.
  const double reach = 0.5 * 3.0 + 1.5 + kUndergrowthClearanceM;  // widest trunk and bush
  for (long i = i0; i <= i1; ++i) {
    for (long j = j0; j <= j1; ++j) {
      const Rect tile{i * kUndergrowthTileM, j * kUndergrowthTileM, (i + 1) * kUndergrowthTileM,
                      (j + 1) * kUndergrowthTileM};
      std::vector<Stem> near;
      for (const Stem& s : stems) {
        if (s.xy_m.x() > tile.min_x - reach && s.xy_m.x() < tile.max_x + reach &&
            s.xy_m.y() > tile.min_y - reach && s.xy_m.y() < tile.max_y + reach) {
          near.push_back(s);
        }
      }
      core::Rng rng(core::hash_cell(seed ^ kUndergrowthSalt, i, j));
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
      std::poisson_distribution<int> count(o.undergrowth_per_m2 * tile.area());
      const int n = std::min(count(rng), 1 << 19);
      for (int k = 0; k < n; ++k) {
        // Every draw is made whether or not the plant is kept: the others stay the same.
        const Vec2 xy(uniform(tile.min_x, tile.max_x), uniform(tile.min_y, tile.max_y));
        const bool sapling = u01(rng) < o.undergrowth_sapling_share;
        const double top = uniform(o.undergrowth_min_height_m, o.undergrowth_max_height_m);
        const double size = u01(rng), stem_u = u01(rng), lean_u = u01(rng),
                     az = uniform(0, 2 * core::kPi);
        // A sapling's leafy top, or a bush reaching from near the ground to `top`.
        const double rad = sapling ? std::min(0.2 + 0.3 * size, 0.4 * top)
                                   : std::min(0.35 + 0.75 * size, 0.5 * top);
        if (!area.contains(xy) || !clear_of_stems(xy, rad, near)) continue;
        const double z = ground.height(xy.x(), xy.y());
        Tree t;
        t.undergrowth = true;
        t.stem.id = kUndergrowthIdBit | (static_cast<std::uint64_t>(i & 0xFFFFF) << 40) |
                    (static_cast<std::uint64_t>(j & 0xFFFFF) << 20) | static_cast<std::uint64_t>(k);
        t.stem.xy_m = xy;
        t.stem.height_m = top;
        const Vec3 centre(xy.x() + (sapling ? 0.15 * rad * std::cos(az) * lean_u : 0.0),
                          xy.y() + (sapling ? 0.15 * rad * std::sin(az) * lean_u : 0.0),
                          z + top - rad);
        const double stem_r = sapling ? 0.008 + 0.012 * stem_u : 0.01;
        t.stem.dbh_m = 2 * stem_r;
        t.trunk = Cylinder{Vec3(xy.x(), xy.y(), z - 0.1), centre, stem_r};
        t.foliage.push_back({Sphere{centre, rad}, false});
        out.push_back(std::move(t));
      }
    }
  }
  return out;
}

}  // namespace thicket::world
