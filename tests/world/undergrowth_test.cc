// Undergrowth and conifers (issue 14, part 2): saplings and bushes reach the flight band,
// keep clear of the trunks, are the same whichever area asks, are obstacles but never trees;
// a conifer share leaves broadleaf trees as they were.
#include "thicket/world/undergrowth.h"

#include <gtest/gtest.h>

#include <map>

#include "thicket/world/forest.h"
#include "thicket/world/world_file.h"

namespace thicket::world {
namespace {

WorldSpec spec_with_undergrowth(double per_m2, const Rect& extent, std::uint64_t seed = 3) {
  WorldSpec spec;
  spec.seed = seed;
  spec.extent = extent;
  spec.tree_shape.undergrowth_per_m2 = per_m2;
  spec.stems = ForestGenerator(ForestGeneratorOptions{}, seed).stems_in(extent);
  return spec;
}

TEST(Undergrowth, ReachesTheFlightBandClearOfTheTrunks) {
  const WorldSpec spec = spec_with_undergrowth(0.1, {0, 0, 60, 60});
  const Ground ground(spec.ground, spec.seed);
  const auto plants = grow_undergrowth(spec.extent, spec.stems, ground, spec.tree_shape, spec.seed);
  // A Poisson count of mean 360, less the plants too near a trunk.
  EXPECT_GT(plants.size(), 250u);
  EXPECT_LT(plants.size(), 420u);
  int saplings = 0, in_band = 0;
  for (const Tree& t : plants) {
    ASSERT_TRUE(t.undergrowth);
    ASSERT_EQ(t.foliage.size(), 1u);
    const Sphere& s = t.foliage[0].sphere;
    const double top = s.center.z() + s.radius_m;
    EXPECT_GE(top, spec.tree_shape.undergrowth_min_height_m - 1e-9);
    EXPECT_LE(top, spec.tree_shape.undergrowth_max_height_m + 1e-9);
    EXPECT_GE(s.center.z() - s.radius_m, -1e-9);  // nothing below the ground
    in_band += top > 1.5;
    saplings += s.radius_m <= 0.5 && t.trunk.radius_m > 0.01;
    EXPECT_NE(t.stem.id >> 63, 0u);  // ids apart from every stem's
    for (const Stem& stem : spec.stems) {
      EXPECT_GE((stem.xy_m - t.stem.xy_m).norm(),
                0.5 * stem.dbh_m + s.radius_m + kUndergrowthClearanceM - 1e-9);
    }
  }
  EXPECT_GT(in_band, static_cast<int>(plants.size()) / 3);
  EXPECT_GT(saplings, static_cast<int>(plants.size()) / 5);
  EXPECT_TRUE(grow_undergrowth(spec.extent, spec.stems, ground, TreeShapeOptions{}, 3).empty());
}

TEST(Undergrowth, IsTheSameWhicheverAreaAsks) {
  const WorldSpec spec = spec_with_undergrowth(0.05, {0, 0, 64, 64});
  const Ground ground(spec.ground, spec.seed);
  std::map<std::uint64_t, Vec2> whole;
  for (const Tree& t : grow_undergrowth(spec.extent, spec.stems, ground, spec.tree_shape, 3)) {
    whole[t.stem.id] = t.stem.xy_m;
  }
  std::size_t count = 0;
  for (const Rect& part : {Rect{0, 0, 30, 64}, Rect{30, 0, 64, 64}}) {
    for (const Tree& t : grow_undergrowth(part, spec.stems, ground, spec.tree_shape, 3)) {
      ++count;
      ASSERT_TRUE(whole.count(t.stem.id)) << t.stem.id;
      EXPECT_EQ(whole[t.stem.id], t.stem.xy_m);
    }
  }
  EXPECT_EQ(count, whole.size());
}

TEST(Undergrowth, IsAnObstacleButNeverATrunk) {
  const WorldSpec spec = spec_with_undergrowth(0.2, {0, 0, 40, 40});
  const Forest forest = build_forest(spec);
  ASSERT_GT(forest.trees().size(), spec.stems.size());
  for (std::size_t i = 0; i < spec.stems.size(); ++i) {
    EXPECT_EQ(forest.trees()[i].stem.id, spec.stems[i].id);  // the stems' trees come first
  }
  const Tree& plant = forest.trees()[spec.stems.size()];
  ASSERT_TRUE(plant.undergrowth);
  for (const Primitive& p : forest.primitives()) {
    if (forest.trees()[p.tree].undergrowth) {
      EXPECT_NE(p.kind, ObstacleKind::kTrunk);
    }
  }
  const Sphere& s = plant.foliage[0].sphere;
  const auto contact = forest.sphere_collision(s.center, 0.1);
  ASSERT_TRUE(contact.has_value());  // this plant's, or another plant's it overlaps
  bool undergrowth = false;
  for (const Tree& t : forest.trees())
    undergrowth |= t.stem.id == contact->obstacle_id && t.undergrowth;
  EXPECT_TRUE(undergrowth) << contact->obstacle_id;
}

TEST(Conifers, ShareDrawnPerForestAndBroadleafTreesUnchanged) {
  TreeShapeOptions broadleaf, mixed;
  mixed.conifer_share_min = 0.3;
  mixed.conifer_share_max = 0.7;
  const double share = conifer_share(mixed, 11);
  EXPECT_GE(share, 0.3);
  EXPECT_LE(share, 0.7);
  EXPECT_NE(share, conifer_share(mixed, 12));
  const auto stems = ForestGenerator(ForestGeneratorOptions{}, 11).stems_in({0, 0, 80, 80});
  int conifers = 0;
  for (const Stem& s : stems) {
    const Tree a = grow_tree(s, 0.0, broadleaf, 11), b = grow_tree(s, 0.0, mixed, 11);
    bool b_crown = false;
    for (const auto& f : b.foliage) b_crown |= f.crown;
    if (!b_crown && b.foliage.size() >= static_cast<std::size_t>(mixed.crown_spheres + 3)) {
      ++conifers;  // evergreen: a cone of spheres that winter keeps, reaching low
      EXPECT_LT(b.foliage[0].sphere.center.z(), 0.4 * b.stem.height_m + 1.0);
      continue;
    }
    ASSERT_EQ(a.foliage.size(), b.foliage.size());
    for (std::size_t k = 0; k < a.foliage.size(); ++k) {
      EXPECT_EQ(a.foliage[k].sphere.center, b.foliage[k].sphere.center);
    }
    EXPECT_EQ(a.trunk.b, b.trunk.b);
  }
  const double measured = static_cast<double>(conifers) / static_cast<double>(stems.size());
  EXPECT_NEAR(measured, share, 0.12) << stems.size() << " stems";
}

}  // namespace
}  // namespace thicket::world
