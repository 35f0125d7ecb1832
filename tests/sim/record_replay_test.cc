// Record and replay: the sensor messages of a seeded simulated flight, fed to a fresh flight
// stack built with the same options, give the same commands, bit for bit.
#include <gtest/gtest.h>

#include "thicket/sim/depth_perception.h"
#include "thicket/sim/flight_loop.h"
#include "thicket/stack/message_log.h"
#include "thicket/world/world_file.h"

namespace thicket::sim {
namespace {

core::PinholeCamera camera(double pitch_deg, double z_m) {
  core::CameraOptions c;
  c.mount_xyz_m = {0.1, 0, z_m};
  c.mount_pitch_deg = pitch_deg;
  return core::PinholeCamera(c);
}

bool same(const core::MotionCommand& a, const core::MotionCommand& b) {
  return a.mode == b.mode && a.setpoint == b.setpoint && a.yaw_rate_rad_s == b.yaw_rate_rad_s;
}

void expect_replay_matches(stack::PerceptionMode mode, FrontSensor& eyes, double distance_m) {
  world::WorldSpec spec;
  spec.seed = 6;
  spec.extent = {0, -15, 40, 15};
  spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, 6).stems_in(spec.extent);
  FixedForestSource forest(world::build_forest(spec), spec.extent);
  const auto library = planning::TrajectoryLibrary::build({});
  stack::FlightStackOptions so;
  so.perception = mode;
  so.pose = stack::PoseSource::kFlowOdometry;
  const core::PinholeCamera down = camera(90.0, -0.05);

  stack::MessageLog log;
  stack::FlightStack flown(so, library, down);
  flown.record_into(&log);
  SensorRig rig({}, {}, down, {}, {}, true, 17);
  FlightOptions o;
  o.distance_m = distance_m;
  const FlightResult r = fly(forest, eyes, rig, flown, o, {}, {}, 5);
  ASSERT_GE(r.progress_m, distance_m);
  ASSERT_GT(log.commands.size(), 200u);

  stack::FlightStack fresh(so, library, down);
  const auto replayed = stack::replay(log, fresh);
  ASSERT_EQ(replayed.size(), log.commands.size());
  std::size_t differ = 0, moving = 0;
  for (std::size_t i = 0; i < replayed.size(); ++i) {
    if (!same(replayed[i], log.commands[i])) ++differ;
    if (log.commands[i].setpoint.head<2>().norm() > 0.5) ++moving;
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(moving, replayed.size() / 2);  // the flight flew: the commands are not all zero
}

TEST(RecordReplay, KnownObstaclesOnFlowOdometry) {
  KnownObstacles eyes(camera(0.0, 0.0), {});
  expect_replay_matches(stack::PerceptionMode::kPoints, eyes, 25.0);
}

TEST(RecordReplay, GroundTruthDepthOnFlowOdometry) {
  RenderedDepth eyes(DepthSource::kGroundTruth, {}, camera(0.0, 0.0), {});
  expect_replay_matches(stack::PerceptionMode::kDepthImage, eyes, 20.0);
}

}  // namespace
}  // namespace thicket::sim
