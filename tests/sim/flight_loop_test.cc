#include "thicket/sim/flight_loop.h"

#include <gtest/gtest.h>

#include "thicket/world/world_file.h"
#include "vehicle_setup.h"

namespace thicket::sim {
namespace {

using test::down_camera;
using test::front_camera;
using test::library;
using test::points_stack;

FixedForestSource dense_plot(std::uint64_t seed) {
  world::WorldSpec spec;
  spec.seed = seed;
  spec.extent = {0, -20, 60, 20};
  spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, seed).stems_in(spec.extent);
  return FixedForestSource(world::build_forest(spec), spec.extent);
}

// A stack, its IMU and sonar (no downward camera), flown through `forest`.
FlightResult fly_points(ForestSource& forest, FrontSensor& eyes, const FlightOptions& o,
                        std::uint64_t seed, const FlightHooks& hooks = {},
                        const stack::FlightStackOptions& so = points_stack(),
                        const VehicleOptions& vehicle = {}) {
  stack::FlightStack stack(so, library(), down_camera());
  SensorRig rig({}, {}, down_camera(), {}, {}, false, seed + 100);
  return fly(forest, eyes, rig, stack, o, vehicle, {}, seed, hooks);
}

// Sees nothing: the vehicle flies straight into whatever is ahead.
class Blind : public NoPerception {
 public:
  void capture(const world::Forest& f, const VehicleState& s, double t_s,
               StackLink& stack) override {
    ++frames;
    NoPerception::capture(f, s, t_s, stack);
  }
  int frames = 0;
};

TEST(FlightLoop, KnownObstaclesAreAvoidedAndTheRunIsRepeatable) {
  FlightOptions o;
  o.distance_m = 150;
  auto forest_a = dense_plot(5);
  auto forest_b = dense_plot(5);
  KnownObstacles eyes_a(front_camera(), {}), eyes_b(front_camera(), {});
  const auto a = fly_points(forest_a, eyes_a, o, 3);
  const auto b = fly_points(forest_b, eyes_b, o, 3);
  EXPECT_FALSE(a.timed_out);
  EXPECT_GE(a.progress_m, 150.0);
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
  const auto r = fly_points(forest, blind, o, 1);
  EXPECT_GE(r.progress_m, 120.0);
  EXPECT_GT(r.interventions.size(), 0u);
  EXPECT_LT(r.encounters.avoided_pct(), 100.0);
  for (const auto& i : r.interventions) EXPECT_GT(i.t_s, 0.0);
  EXPECT_NEAR(r.mean_distance_between_interventions_m(),
              r.progress_m / (r.interventions.size() + 1), 1e-9);
}

TEST(FlightLoop, HeightIsHeldOnTheSonar) {
  FlightOptions o;
  o.distance_m = 40;
  world::WorldSpec spec;
  spec.extent = {0, -50, 200, 50};
  FixedForestSource forest(world::build_forest(spec), spec.extent);
  Blind blind;
  auto so = points_stack();
  so.altitude.height_m = 2.2;
  const auto r = fly_points(forest, blind, o, 4, {}, so);
  ASSERT_GT(r.trajectory.size(), 50u);
  const world::Ground& ground = forest.around({0, 0}).ground();
  for (std::size_t i = r.trajectory.size() / 2; i < r.trajectory.size(); ++i) {
    const core::Vec3 p = r.trajectory[i].T_world_body.translation();
    EXPECT_NEAR(p.z() - ground.height(p.x(), p.y()), 2.2, 0.25);
  }
}

// The truth with a sideways drift that grows at kDriftM_s from every reset.
class DriftingPose : public PoseSensor {
 public:
  core::Pose measure(const VehicleState& truth, double t_s) override {
    if (t0_s_ < 0) t0_s_ = t_s;
    core::Pose T = truth.T_world_body;
    T.translation().y() += kDriftM_s * (t_s - t0_s_);
    return T;
  }
  void reset() override {
    t0_s_ = -1;
    ++resets;
  }
  static constexpr double kDriftM_s = 0.05;
  int resets = 0;

 private:
  double t0_s_ = -1;
};

TEST(FlightLoop, PerceptionRunsAtItsOwnRate) {
  FlightOptions o;
  o.distance_m = 40;
  auto so = points_stack();
  so.perception_rate_hz = 10;
  auto forest = dense_plot(7);
  Blind eyes;
  const auto r = fly_points(forest, eyes, o, 1, {}, so);
  // One frame every 0.1 s of simulated time (the first at t = 0).
  EXPECT_NEAR(eyes.frames, r.time_s * 10.0, 2.0);
  EXPECT_EQ(r.perception_ms.size(), static_cast<std::size_t>(eyes.frames));
  EXPECT_NEAR(static_cast<double>(r.replans.size()), r.time_s * 5.0, 2.0);
}

TEST(FlightLoop, InterventionsAreClassifiedByTheHook) {
  FlightOptions o;
  o.distance_m = 120;
  auto forest = dense_plot(7);
  Blind blind;
  FlightHooks hooks;
  int calls = 0;
  hooks.on_intervention = [&](const world::Forest& f, const world::Contact& c, const core::Vec3& p,
                              double) {
    ++calls;
    EXPECT_LE(f.nearest(p, 3.0).distance_m, o.airframe_radius_m + 1e-6);
    return std::string(c.kind == world::ObstacleKind::kTrunk ? "trunk" : "other");
  };
  const auto r = fly_points(forest, blind, o, 1, hooks);
  ASSERT_GT(r.interventions.size(), 0u);
  EXPECT_EQ(calls, static_cast<int>(r.interventions.size()));
  for (const auto& iv : r.interventions) {
    EXPECT_EQ(iv.failure, iv.kind == world::ObstacleKind::kTrunk ? "trunk" : "other");
  }
}

TEST(FlightLoop, TheStackFliesOnThePoseItIsGiven) {
  // No trees: only the goal terms steer. Believing itself to drift left, the vehicle steers
  // right of the goal line by as much.
  FlightOptions o;
  o.distance_m = 80;
  world::WorldSpec spec;
  spec.extent = {0, -50, 200, 50};
  FixedForestSource forest(world::build_forest(spec), spec.extent);
  KnownObstacles eyes(front_camera(), {});
  DriftingPose pose;
  FlightHooks hooks;
  hooks.pose = &pose;
  const auto r = fly_points(forest, eyes, o, 3, hooks);
  EXPECT_EQ(pose.resets, 1);
  ASSERT_GT(r.trajectory.size(), 100u);
  const auto& first = r.trajectory.front();
  const auto& last = r.trajectory.back();
  const double drift_m = DriftingPose::kDriftM_s * (last.t_s - first.t_s);
  EXPECT_NEAR(last.T_world_body_estimate.translation().y() - last.T_world_body.translation().y(),
              drift_m, 0.05);
  EXPECT_NEAR(last.T_world_body.translation().y() - first.T_world_body.translation().y(), -drift_m,
              0.4);
  EXPECT_GT(drift_m, 1.5);
}

TEST(FlightLoop, TheRoverDrivesOnTheGroundAndAvoidsKnownTrees) {
  FlightOptions o;
  o.distance_m = 60;
  auto forest = dense_plot(5);
  KnownObstacles eyes(front_camera(), {});
  VehicleOptions rover;
  rover.kind = VehicleKind::kRover;
  auto so = points_stack();
  so.altitude.enabled = false;
  so.pursuit.max_speed_m_s = rover.rover.max_speed_m_s;
  const auto r = fly_points(forest, eyes, o, 3, {}, so, rover);
  EXPECT_FALSE(r.timed_out);
  EXPECT_GE(r.progress_m, 60.0);
  // At most its own top speed, and on the ground (not at the flight height).
  EXPECT_GE(r.time_s, 60.0 / rover.rover.max_speed_m_s);
  for (const auto& s : r.trajectory) {
    EXPECT_NEAR(s.T_world_body.translation().z(), rover.rover.body_height_m, 0.3);
  }
  EXPECT_GT(r.encounters.encountered, 3);
  EXPECT_GE(r.encounters.avoided_pct(), 80.0);
}

}  // namespace
}  // namespace thicket::sim
