// The vehicle heads home (the goal direction, +x): seeded closed-loop statistics over short
// episodes at the paper's high clutter, and the pilot's help for a vehicle that is lost.
#include <gtest/gtest.h>

#include "thicket/sim/flight_loop.h"
#include "thicket/world/world_file.h"
#include "vehicle_setup.h"

namespace thicket::sim {
namespace {

using test::down_camera;
using test::front_camera;
using test::library;
using test::points_stack;

FlightResult fly_known(ForestSource& forest, const FlightOptions& o, std::uint64_t seed) {
  stack::FlightStack stack(points_stack(), library(), down_camera());
  SensorRig rig({}, {}, down_camera(), {}, {}, false, seed + 100);
  KnownObstacles eyes(front_camera(), {});
  return fly(forest, eyes, rig, stack, o, {}, {}, seed);
}

TEST(Homing, HighClutterEpisodesMakeProgressAndNeverHeadAwayLong) {
  // 16 episodes of 60 m through generated forests at one tree per 36 m^2.
  FlightOptions o;
  o.distance_m = 60;
  double progress_m = 0, path_m = 0, longest_away_s = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    StreamingForestSource forest(world::StreamingForest({}, {}, {}, {}, seed));
    const FlightResult r = fly_known(forest, o, seed);
    EXPECT_FALSE(r.timed_out) << "seed " << seed;
    EXPECT_GE(r.progress_m, 60.0);
    progress_m += r.progress_m;
    path_m += r.path_m;
    longest_away_s = std::max(longest_away_s, r.longest_heading_away_s);
  }
  std::printf("progress %.0f m of %.0f m path (%.1f %%), longest heading away %.1f s\n", progress_m,
              path_m, 100.0 * progress_m / path_m, longest_away_s);
  EXPECT_GE(progress_m, 0.9 * path_m);
  EXPECT_LE(longest_away_s, 5.0);
}

TEST(Homing, AVehicleThatMakesNoProgressIsLostAndBroughtBack) {
  // A wall of trunks across the way, longer than the plot is wide: no way through.
  world::WorldSpec spec;
  spec.seed = 3;
  spec.extent = {0, -20, 20, 20};
  std::uint64_t id = 1;
  for (double y = -80; y <= 80; y += 0.35) spec.stems.push_back({id++, {10.0, y}, 0.3, 12.0});
  FixedForestSource forest(world::build_forest(spec), spec.extent);
  FlightOptions o;
  o.distance_m = 50;
  o.lost_after_s = 20;
  o.timeout_factor = 3;  // 75 s
  const FlightResult r = fly_known(forest, o, 2);
  EXPECT_TRUE(r.timed_out);
  EXPECT_LT(r.progress_m, 10.0 + o.crossing_margin_m);  // never past the wall
  int lost = 0;
  for (const auto& iv : r.interventions) {
    if (!iv.lost) continue;
    ++lost;
    EXPECT_EQ(iv.failure, "lost");
  }
  EXPECT_GE(lost, 2);
  EXPECT_GT(r.interventions_per_km(), 0.0);
}

}  // namespace
}  // namespace thicket::sim
