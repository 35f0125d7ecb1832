#include "thicket/stack/flight_stack_options.h"

#include "thicket/core/config.h"

namespace thicket::stack {

const char* to_string(PerceptionMode m) {
  switch (m) {
    case PerceptionMode::kMonocular:
      return "monocular";
    case PerceptionMode::kDepthImage:
      return "depth_image";
    case PerceptionMode::kPoints:
      return "points";
  }
  return "?";
}

const char* to_string(PoseSource p) {
  return p == PoseSource::kFlowOdometry ? "flow_odometry" : "external";
}

namespace {

void describe_own(core::ConfigSchema& s, const std::string& p, FlightStackOptions& o) {
  s.add(p + ".perception_rate_hz", &o.perception_rate_hz, "Hz",
        "front frames (or depth frames, point sets) turned into obstacle points per second")
      .min(1)
      .max(60);
  s.add(p + ".max_pair_gap_s", &o.max_pair_gap_s, "s",
        "monocular: the frame before (for optical flow) is at most this much older")
      .min(0, true)
      .max(1);
  s.add(p + ".altitude.enabled", &o.altitude.enabled, "",
        "hold the height above the ground (false: no vertical command, a ground vehicle)");
  s.add(p + ".altitude.height_m", &o.altitude.height_m, "m",
        "height above the ground held, on the sonar height")
      .min(0.3)
      .max(50);
  s.add(p + ".altitude.gain_1_s", &o.altitude.gain_1_s, "1/s", "climb rate per m of height error")
      .min(0)
      .max(20);
  s.add(p + ".altitude.max_rate_m_s", &o.altitude.max_rate_m_s, "m/s", "bound of the climb rate")
      .min(0, true)
      .max(10);
  s.add(p + ".safety.slow_after_s", &o.safety.slow_after_s, "s",
        "perception or an ok pose older than this: the command slows down")
      .min(0, true)
      .max(60);
  s.add(p + ".safety.hold_after_s", &o.safety.hold_after_s, "s",
        "perception or an ok pose older than this: the command holds (hover, no yaw)")
      .min(0, true)
      .max(600);
  s.add(p + ".safety.slow_factor", &o.safety.slow_factor, "",
        "horizontal command scale while slowing")
      .min(0)
      .max(1);
  s.add(p + ".homing.commit_above_deg", &o.homing.commit_above_deg, "deg",
        "heading error from the goal above this: the turn side is kept (the shorter way)")
      .min(0)
      .max(180);
  s.add(p + ".homing.release_below_deg", &o.homing.release_below_deg, "deg",
        "... until the heading error is back under this")
      .min(0)
      .max(180);
  s.check(p + ".homing.release_below_deg", "must be <= " + p + ".homing.commit_above_deg",
          [&o] { return o.homing.release_below_deg <= o.homing.commit_above_deg; });
  s.add(p + ".homing.dead_end_after_s", &o.homing.dead_end_after_s, "s",
        "every trajectory in collision this long: a dead end, back off along the path flown")
      .min(0.2)
      .max(600);
  s.add(p + ".homing.back_off_m", &o.homing.back_off_m, "m", "how far to back off")
      .min(0.1)
      .max(50);
  s.add(p + ".homing.back_off_speed_m_s", &o.homing.back_off_speed_m_s, "m/s",
        "backing-off speed (no turning)")
      .min(0, true)
      .max(5);
  s.check(p + ".safety.hold_after_s", "must be >= " + p + ".safety.slow_after_s",
          [&o] { return o.safety.hold_after_s >= o.safety.slow_after_s; });
}

}  // namespace

void describe(core::ConfigSchema& s, const std::string& p, FlightStackOptions& o) {
  describe_own(s, p, o);
  perception::describe(s, "perception.patch_grid", o.depth_grid);
  perception::describe(s, "perception.labels", o.depth_labels);
  planning::describe(s, "planning.points", o.projection);
  planning::describe(s, "planning.memory", o.memory);
  planning::describe(s, "planning.planner", o.planner);
  control::describe(s, "control.pursuit", o.pursuit);
  odometry::describe(s, "odometry.flow", o.odometry);
}

void describe(core::ConfigSchema& s, const std::string& p, LatencyOptions& o) {
  s.add(p + ".compute_slowdown", &o.compute_slowdown, "",
        "perception's measured thread CPU time times this is its compute time in the flight's "
        "time (a slower target computer; 0: none; not reproducible when > 0)")
      .min(0)
      .max(100);
  s.add(p + ".compute_fixed_s", &o.compute_fixed_s, "s",
        "a fixed compute time of each perceived frame, added (the paper's depth ran on a base "
        "station: docs/results.md, \"The realistic world\")")
      .min(0)
      .max(10);
  s.add(p + ".transport_s", &o.transport_s, "s",
        "the frame's trip to the perception computer and the points' back")
      .min(0)
      .max(10);
}

void validate(const FlightStackOptions& opts) {
  core::validate(opts, "stack");
  core::validate(opts.latency, "sim.latency");
}

}  // namespace thicket::stack
