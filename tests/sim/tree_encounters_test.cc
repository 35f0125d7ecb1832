#include "thicket/sim/tree_encounters.h"

#include <gtest/gtest.h>

#include "thicket/world/world_file.h"

namespace thicket::sim {
namespace {

// Two trees on the x axis: a large one at x = 10, a thin one at x = 20, both at y = 0.
world::Forest two_trees() {
  world::WorldSpec spec;
  spec.seed = 2;
  spec.extent = {0, -10, 30, 10};
  spec.tree_shape.lean_max_deg = 0.0;  // upright trunks: distances are exact
  spec.stems = {{1, {10.0, 0.0}, 0.40, 12.0}, {2, {20.0, 0.0}, 0.10, 8.0}};
  return world::build_forest(spec);
}

TEST(TreeEncounters, PassingNearEncountersAndAvoids) {
  const world::Forest f = two_trees();
  TreeEncounters e;
  // A line at y = 2.1: 1.9 m from the large trunk's surface (radius 0.2), 2.05 m from the thin
  // one's.
  for (double x = 0; x <= 30; x += 0.1) e.observe(f, {x, 2.1, 1.5});
  auto c = e.counts();
  EXPECT_EQ(c.encountered, 1);
  EXPECT_EQ(c.large_encountered, 1);
  EXPECT_EQ(c.small_encountered, 0);
  EXPECT_DOUBLE_EQ(c.avoided_pct(), 100.0);
  // Closer to the thin one: both encountered.
  for (double x = 0; x <= 30; x += 0.1) e.observe(f, {x, 1.9, 1.5});
  c = e.counts();
  EXPECT_EQ(c.encountered, 2);
  EXPECT_EQ(c.small_avoided, 1);
}

TEST(TreeEncounters, AHitIsEncounteredAndNotAvoidedOnce) {
  const world::Forest f = two_trees();
  TreeEncounters e;
  e.hit(f, 2);                                                        // the thin one
  for (double x = 0; x <= 30; x += 0.1) e.observe(f, {x, 0.5, 1.5});  // passes both again
  const auto c = e.counts();
  EXPECT_EQ(c.encountered, 2);
  EXPECT_EQ(c.avoided, 1);
  EXPECT_EQ(c.small_avoided, 0);
  EXPECT_NEAR(c.avoided_pct(), 50.0, 1e-9);
  EXPECT_TRUE(e.was_hit(2));
  EXPECT_FALSE(e.was_hit(1));
}

TEST(TreeEncounters, NothingEncounteredIsNothingFailed) {
  const world::Forest f = two_trees();
  TreeEncounters e;
  for (double x = 0; x <= 30; x += 0.5) e.observe(f, {x, 8.0, 1.5});
  EXPECT_EQ(e.counts().encountered, 0);
  EXPECT_DOUBLE_EQ(e.counts().avoided_pct(), 100.0);
}

}  // namespace
}  // namespace thicket::sim
