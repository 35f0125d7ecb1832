// Every option of the flight stack (stack::FlightStack), composed of its components' options.
#pragma once

#include <string>

#include "thicket/control/pure_pursuit.h"
#include "thicket/odometry/flow_odometry.h"
#include "thicket/perception/patch_grid.h"
#include "thicket/perception/patch_labels.h"
#include "thicket/planning/fading_memory.h"
#include "thicket/planning/planner.h"
#include "thicket/planning/points.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::stack {

// Where obstacle points come from.
enum class PerceptionMode {
  kMonocular,   // front frames -> depth predictor (needs a model)
  kDepthImage,  // depth frames (stereo, lidar) -> patch depths
  kPoints,      // point sets (known obstacles, motion capture, hardware in the loop)
};
// Where the pose comes from.
enum class PoseSource {
  kFlowOdometry,  // downward camera, IMU and sonar (the paper's)
  kExternal,      // pose readings (motion capture, the simulator's truth)
};

const char* to_string(PerceptionMode m);
const char* to_string(PoseSource p);

// The altitude hold: a climb rate toward height_m above the ground, from the sonar height
// the odometry filters (range times the cosine of the tilt).
struct AltitudeOptions {
  bool enabled = true;        // false: no vertical command (a ground vehicle)
  double height_m = 1.5;      // height above the ground to hold
  double gain_1_s = 1.5;      // climb rate per m of height error
  double max_rate_m_s = 1.0;  // bound of the climb rate
};

// What the stack does when its inputs go stale or bad, as an autopilot's failsafe does.
struct SafetyOptions {
  double slow_after_s = 0.6;  // perception or ok odometry older than this: slow down
  double hold_after_s = 2.0;  // ... older than this: hold (hover, no yaw)
  double slow_factor = 0.5;   // horizontal command scale when slowing
};

// Perception's delay in the stack's time. In the paper the front stream goes to a base
// station and the points come back (sec. "System Overview"). A simulated flight's time does
// not pass while the stack computes, so the delay is modelled here: a frame's points reach
// the planner at capture time + transport_s + its compute time, and a frame captured while
// the one before is still being computed is dropped. On a vehicle, where time passes by
// itself, all three are 0 (the default); a simulated flight sets them from sim.latency.
struct LatencyOptions {
  double compute_slowdown = 0.0;  // perception's thread CPU time times this is its compute time
  double compute_fixed_s = 0.0;   // ... plus this (deterministic: replays give the same flight)
  double transport_s = 0.0;       // the frame's trip to the perception computer and back
};

// Heading home, as a pilot would: a turn side kept once chosen, blocked turns toward the goal
// heading by the shorter way, and a way out of dead ends.
struct HomingOptions {
  // Heading error above this: turn in place the shorter way (at control.pursuit's
  // max_yaw_rate_rad_s), and keep that side...
  double commit_above_deg = 100.0;
  double release_below_deg = 30.0;  // ... until the error is back under this
  double dead_end_after_s = 3.0;    // blocked (all in collision) this long: back off
  double back_off_m = 2.0;          // along the path just flown, this far
  double back_off_speed_m_s = 0.5;  // at this speed, without turning
};

struct FlightStackOptions {
  PerceptionMode perception = PerceptionMode::kPoints;
  bool multiple_predictions = true;  // monocular: nominal, near and far (else nominal only)
  PoseSource pose = PoseSource::kExternal;
  double perception_rate_hz = 5.0;  // front frames (or depth, points) used per second
  double max_pair_gap_s = 0.1;      // monocular: the frame before must be at most this older
  perception::PatchGridOptions depth_grid;     // depth images: patches (as the predictor's)
  perception::PatchLabelOptions depth_labels;  // ... and a patch's depth from its pixels
  planning::ProjectionOptions projection;      // planning.points
  planning::FadingMemoryOptions memory;        // planning.memory
  planning::PlannerOptions planner;            // planning.planner
  control::PurePursuitOptions pursuit;         // control.pursuit
  odometry::FlowOdometryOptions odometry;      // odometry.flow
  AltitudeOptions altitude;                    // stack.altitude
  SafetyOptions safety;                        // stack.safety
  LatencyOptions latency;                      // not configured: the simulator's sim.latency
  HomingOptions homing;                        // stack.homing
};

// Binds the stack's own keys under `prefix` (stack.*) and its components' under theirs
// (planning.points, planning.memory, planning.planner, control.pursuit, odometry.flow,
// perception.patch_grid and perception.labels stay where the components keep them).
void describe(core::ConfigSchema& schema, const std::string& prefix, FlightStackOptions& opts);
// Every rule of describe() on the values of `opts` (as a YAML file would be checked); throws
// core::ConfigError naming the key and the rule.
void validate(const FlightStackOptions& opts);

// Binds the latency's keys under `prefix` (sim.latency: only a simulated flight has them).
void describe(core::ConfigSchema& schema, const std::string& prefix, LatencyOptions& opts);

}  // namespace thicket::stack
