#include "thicket/world/tree.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/random.h"
#include "thicket/world/limits.h"

namespace thicket::world {

void describe(core::ConfigSchema& s, const std::string& p, TreeShapeOptions& o) {
  s.add(p + ".height_base_m", &o.height_base_m, "m", "allometry: height of the thinnest tree")
      .min(1);
  s.add(p + ".height_scale_m", &o.height_scale_m, "m", "allometry: height gained by thick trees")
      .min(0);
  s.add(p + ".height_jitter", &o.height_jitter, "", "relative random spread of tree height")
      .min(0)
      .max(0.5);
  s.add(p + ".lean_max_deg", &o.lean_max_deg, "deg", "largest lean of a trunk from vertical")
      .min(0)
      .max(20);
  s.add(p + ".crown_base_fraction", &o.crown_base_fraction, "",
        "share of the height where the crown starts")
      .min(0.2)
      .max(0.95);
  s.add(p + ".crown_radius_per_m", &o.crown_radius_per_m, "m/m",
        "crown sphere radius per metre of tree height")
      .min(0)
      .max(0.5);
  s.add(p + ".crown_spheres", &o.crown_spheres, "", "spheres that make up a crown").min(0).max(8);
  s.add(p + ".branches_max", &o.branches_max, "", "branches per tree, uniform in [0, max]")
      .min(0)
      .max(20);
  s.add(p + ".branch_low_share", &o.branch_low_share, "",
        "share of branches at flight height (0.8 to 3 m)")
      .min(0)
      .max(1);
  s.add(p + ".branch_length_m", &o.branch_length_m, "m", "mean branch length").min(0.1).max(5);
  s.add(p + ".branch_radius_m", &o.branch_radius_m, "m", "branch radius").min(0.005).max(0.2);
  s.add(p + ".low_leaves_chance", &o.low_leaves_chance, "",
        "chance of a leaf cluster on the trunk at flight height")
      .min(0)
      .max(1);
  s.add(p + ".bush_chance", &o.bush_chance, "", "chance of a bush beside a tree").min(0).max(1);
  s.add(p + ".bush_radius_m", &o.bush_radius_m, "m", "mean bush radius").min(0.1).max(3);
  s.add(p + ".conifer_share_min", &o.conifer_share_min, "",
        "each forest's share of conifers is uniform in [min, max], drawn from its seed")
      .min(0)
      .max(1);
  s.add(p + ".conifer_share_max", &o.conifer_share_max, "", "... and this largest share")
      .min(0)
      .max(1);
  s.add(p + ".undergrowth_per_m2", &o.undergrowth_per_m2, "1/m^2",
        "saplings and bushes in the flight band per square metre (0: none)")
      .min(0)
      .max(1);
  s.add(p + ".undergrowth_sapling_share", &o.undergrowth_sapling_share, "",
        "share of saplings (a thin stem and a leafy top) in the undergrowth; the rest are bushes")
      .min(0)
      .max(1);
  s.add(p + ".undergrowth_min_height_m", &o.undergrowth_min_height_m, "m",
        "undergrowth tops are uniform in [min, max]")
      .min(0.3)
      .max(5);
  s.add(p + ".undergrowth_max_height_m", &o.undergrowth_max_height_m, "m",
        "... and the tallest undergrowth")
      .min(0.3)
      .max(5);
  s.check(p + ".conifer_share_max", "conifer_share_max must be >= conifer_share_min",
          [&o] { return o.conifer_share_max >= o.conifer_share_min; });
  s.check(p + ".undergrowth_max_height_m",
          "undergrowth_max_height_m must be >= undergrowth_min_height_m",
          [&o] { return o.undergrowth_max_height_m >= o.undergrowth_min_height_m; });
  // A grown tree is never taller than a world file may say (world/limits.h).
  s.check(
      p + ".height_base_m",
      "(height_base_m + height_scale_m) * (1 + height_jitter) must be <= 200 m, the largest "
      "tree height",
      [&o] { return (o.height_base_m + o.height_scale_m) * (1 + o.height_jitter) <= kMaxHeightM; });
}

namespace {
constexpr std::uint64_t kSpeciesSalt = 0x5be0cd19137e2179ULL;  // the species draws' own stream
}  // namespace

double conifer_share(const TreeShapeOptions& o, std::uint64_t seed) {
  const double u = core::hash_to_unit(core::hash_combine(seed, kSpeciesSalt));
  return o.conifer_share_min + (o.conifer_share_max - o.conifer_share_min) * u;
}

Tree grow_tree(const Stem& stem, double ground_z_m, const TreeShapeOptions& o, std::uint64_t seed) {
  // The species from a stream of its own, so that broadleaf trees keep their draws.
  const double share = o.conifer_share_max > 0 ? conifer_share(o, seed) : 0.0;
  const bool conifer =
      share > 0 && core::hash_to_unit(core::hash_combine(seed ^ kSpeciesSalt, stem.id)) < share;
  core::Rng rng(core::hash_combine(seed, stem.id));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };

  Tree tree;
  tree.stem = stem;
  const double r = 0.5 * stem.dbh_m;
  const double jitter = uniform(-1, 1);  // drawn always, so a given height grows the same tree
  double h = stem.height_m;
  if (h <= 0) {
    h = (o.height_base_m + o.height_scale_m * (1 - std::exp(-stem.dbh_m / 0.25))) *
        (1 + o.height_jitter * jitter);
  }
  tree.stem.height_m = h;

  const double lean = core::deg_to_rad(o.lean_max_deg) * std::sqrt(u01(rng));
  const double lean_dir = uniform(0, 2 * core::kPi);
  const Vec3 up(std::sin(lean) * std::cos(lean_dir), std::sin(lean) * std::sin(lean_dir),
                std::cos(lean));
  const Vec3 base(stem.xy_m.x(), stem.xy_m.y(), ground_z_m - 0.3);  // sunk into the ground
  tree.trunk = Cylinder{base, base + up * (h + 0.3), r};
  auto on_trunk = [&](double z) { return base + up * ((z - base.z()) / up.z()); };

  const int branches = static_cast<int>(std::floor(uniform(0, o.branches_max + 1 - 1e-9)));
  const double crown_base = o.crown_base_fraction * h;
  for (int i = 0; i < branches; ++i) {
    const bool low = u01(rng) < o.branch_low_share;
    const double z = low ? uniform(0.8, 3.0) : uniform(3.0, std::max(3.5, crown_base));
    const double az = uniform(0, 2 * core::kPi);
    const double rise = uniform(-0.1, 0.6);
    const double len = o.branch_length_m * uniform(0.5, 1.5);
    const Vec3 dir = Vec3(std::cos(az), std::sin(az), rise).normalized();
    const Vec3 a = on_trunk(ground_z_m + z) + dir * (0.5 * r);
    tree.branches.push_back(Cylinder{a, a + dir * len, o.branch_radius_m * uniform(0.6, 1.4)});
  }

  const double crown_r = o.crown_radius_per_m * h;
  if (conifer && crown_r > 0) {
    // A cone: spheres up the trunk from a third of the height, shrinking toward the top.
    const int n = o.crown_spheres + 3;
    const double z0 = ground_z_m + std::max(1.0, 0.3 * h), z1 = ground_z_m + h;
    for (int i = 0; i < n; ++i) {
      const double f = (i + 0.5) / n;
      const double rad = crown_r * 0.9 * (1.0 - 0.8 * f) * uniform(0.85, 1.15);
      tree.foliage.push_back({Sphere{on_trunk(z0 + f * (z1 - z0)), rad}, false});
    }
  }
  for (int i = 0; i < o.crown_spheres && crown_r > 0 && !conifer; ++i) {
    const double z =
        ground_z_m + crown_base + crown_r + uniform(0, std::max(0.0, h - crown_base - 2 * crown_r));
    const double az = uniform(0, 2 * core::kPi);
    const double off = uniform(0, 0.5) * crown_r;
    const Vec3 c =
        on_trunk(std::min(z, ground_z_m + h)) + Vec3(std::cos(az), std::sin(az), 0) * off;
    tree.foliage.push_back({Sphere{c, crown_r * uniform(0.7, 1.1)}, true});
  }
  if (u01(rng) < o.low_leaves_chance) {
    const double az = uniform(0, 2 * core::kPi);
    const double rad = uniform(0.3, 0.8);
    const Vec3 c = on_trunk(ground_z_m + uniform(1.0, 2.5)) +
                   Vec3(std::cos(az), std::sin(az), 0) * (r + 0.6 * rad);
    tree.foliage.push_back({Sphere{c, rad}, false});
  }
  if (u01(rng) < o.bush_chance) {
    const double az = uniform(0, 2 * core::kPi);
    const double rad = o.bush_radius_m * uniform(0.6, 1.4);
    const Vec3 c(stem.xy_m.x() + std::cos(az) * (r + 0.8 * rad),
                 stem.xy_m.y() + std::sin(az) * (r + 0.8 * rad), ground_z_m + 0.4 * rad);
    tree.foliage.push_back({Sphere{c, rad}, false});
  }
  return tree;
}

}  // namespace thicket::world
