#include "thicket/sim/training_flight.h"

#include <gtest/gtest.h>

#include "thicket/core/errors.h"
#include "thicket/world/world_file.h"

namespace thicket::sim {
namespace {

world::Forest dense_forest(world::Rect* area, double density_per_m2 = 1.0 / 36,
                           const world::Rect& extent = {0, -15, 60, 15}) {
  world::WorldSpec spec;
  spec.seed = 11;
  spec.extent = extent;
  world::ForestGeneratorOptions g;  // one tree per 36 m^2 unless told
  g.density_per_m2 = density_per_m2;
  spec.stems = world::ForestGenerator(g, 11).stems_in(spec.extent);
  *area = spec.extent;
  return world::build_forest(spec);
}

TEST(TrainingFlight, KeepsClearOfTreesAndWithinItsBounds) {
  world::Rect area;
  const world::Forest forest = dense_forest(&area);
  TrainingFlightOptions o;
  core::Rng rng(3);
  const auto pairs = plan_training_flight(forest, area, 150, o, rng);
  ASSERT_EQ(pairs.size(), 150u);
  for (const auto& p : pairs) {
    for (const core::Pose* T : {&p.T_world_body, &p.T_world_body_prev}) {
      const core::Vec3 c = T->translation();
      EXPECT_GE(forest.nearest(c, 5.0).distance_m, o.clearance_m - 1e-9);
      EXPECT_TRUE(area.contains(c.head<2>()));
      EXPECT_GE(c.z(), o.height_min_m - 1e-9);
      EXPECT_LE(c.z(), o.height_max_m + 1e-9);
    }
    // The previous frame is one camera period of travel behind.
    const double gap = (p.T_world_body.translation() - p.T_world_body_prev.translation()).norm();
    EXPECT_NEAR(gap, p.speed_m_s / o.camera_rate_hz, 1e-6);
    EXPECT_GE(p.speed_m_s, o.speed_min_m_s);
    EXPECT_LE(p.speed_m_s, o.speed_max_m_s);
    // Forward is mostly +x (the goal direction).
    EXPECT_GT(p.T_world_body.linear()(0, 0), 0.0);
  }
}

TEST(TrainingFlight, SameSeedSamePoses) {
  world::Rect area;
  const world::Forest forest = dense_forest(&area);
  core::Rng a(9), b(9), c(10);
  const auto pa = plan_training_flight(forest, area, 20, {}, a);
  const auto pb = plan_training_flight(forest, area, 20, {}, b);
  const auto pc = plan_training_flight(forest, area, 20, {}, c);
  ASSERT_EQ(pa.size(), pb.size());
  bool any_differs = false;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    EXPECT_TRUE(pa[i].T_world_body.isApprox(pb[i].T_world_body, 0.0));
    any_differs = any_differs || !pa[i].T_world_body.isApprox(pc[i].T_world_body, 1e-9);
  }
  EXPECT_TRUE(any_differs);
}

TEST(TrainingFlight, ClearanceBeyondTheAvoidRadiusIsKept) {
  // The clearance of a saved pose is measured as far out as clearance_m, not only within the
  // avoid radius (where "no tree within 2 m" would pass a pose 2.5 m from a trunk).
  world::Rect area;
  const world::Forest forest = dense_forest(&area);
  TrainingFlightOptions o;
  o.avoid_radius_m = 2.0;
  o.clearance_m = 3.5;
  core::Rng rng(4);
  const auto pairs = plan_training_flight(forest, area, 40, o, rng);
  ASSERT_EQ(pairs.size(), 40u);
  for (const auto& p : pairs) {
    for (const core::Pose* T : {&p.T_world_body, &p.T_world_body_prev}) {
      EXPECT_GE(forest.nearest(T->translation(), 10.0).distance_m, o.clearance_m - 1e-9);
    }
  }
}

TEST(TrainingFlight, AForestTooDenseForTheClearanceIsAnErrorNotAShortList) {
  // A tree per 2 m^2 leaves no place 2 m from every trunk: the caller asked for `count` pairs
  // and must not get fewer silently (it indexes them).
  world::Rect area;
  const world::Forest forest = dense_forest(&area, 0.5, {0, -4, 12, 4});
  TrainingFlightOptions o;
  o.clearance_m = 2.0;
  core::Rng rng(5);
  try {
    plan_training_flight(forest, area, 5, o, rng);
    FAIL() << "expected an InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("clearance_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace thicket::sim
