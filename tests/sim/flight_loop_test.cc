#include "thicket/sim/flight_loop.h"

#include <gtest/gtest.h>

#include "thicket/world/world_file.h"

namespace thicket::sim {
namespace {

FixedForestSource dense_plot(std::uint64_t seed) {
  world::WorldSpec spec;
  spec.seed = seed;
  spec.extent = {0, -20, 60, 20};
  spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, seed).stems_in(spec.extent);
  return FixedForestSource(world::build_forest(spec), spec.extent);
}

core::PinholeCamera front_camera() {
  core::CameraOptions c;
  c.mount_xyz_m = {0.1, 0, 0};
  return core::PinholeCamera(c);
}

const planning::TrajectoryLibrary& library() {
  static const auto lib = planning::TrajectoryLibrary::build({});
  return lib;
}

// Sees nothing: the vehicle flies straight into whatever is ahead.
class Blind : public Perception {
 public:
  std::string name() const override { return "blind"; }
  int interpretations() const override { return 1; }
  std::vector<std::vector<core::Vec3>> perceive(const world::Forest&,
                                                const VehicleState&) override {
    return {{}};
  }
};

TEST(FlightLoop, KnownObstaclesAreAvoidedAndTheRunIsRepeatable) {
  FlightOptions o;
  o.distance_m = 150;
  auto forest_a = dense_plot(5);
  auto forest_b = dense_plot(5);
  KnownObstacles eyes_a(front_camera(), {}), eyes_b(front_camera(), {});
  const auto a = fly(forest_a, eyes_a, library(), o, {}, 3);
  const auto b = fly(forest_b, eyes_b, library(), o, {}, 3);
  EXPECT_FALSE(a.timed_out);
  EXPECT_GE(a.distance_m, 150.0);
  EXPECT_GE(a.crossings, 2);  // a 60 m plot: it has to cross more than once
  EXPECT_GT(a.encounters.encountered, 10);
  EXPECT_GE(a.encounters.avoided_pct(), 90.0);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_TRUE(a.trajectory.back().T_world_body.isApprox(b.trajectory.back().T_world_body, 1e-12));
  EXPECT_EQ(a.interventions.size(), b.interventions.size());
  EXPECT_GT(a.replans.size(), 30u);
}

TEST(FlightLoop, BlindFlightCollidesIsPutBackAndFliesOn) {
  FlightOptions o;
  o.distance_m = 120;
  auto forest = dense_plot(7);
  Blind blind;
  const auto r = fly(forest, blind, library(), o, {}, 1);
  EXPECT_GE(r.distance_m, 120.0);
  EXPECT_GT(r.interventions.size(), 0u);
  EXPECT_LT(r.encounters.avoided_pct(), 100.0);
  for (const auto& i : r.interventions) EXPECT_GT(i.t_s, 0.0);
  EXPECT_NEAR(r.mean_distance_between_interventions_m(),
              r.distance_m / (r.interventions.size() + 1), 1e-9);
}

}  // namespace
}  // namespace thicket::sim
