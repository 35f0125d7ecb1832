// A closed-loop flight through the simulated forest (Dey, Shankar, Zeng et al., sec.
// "Validation of Modules" and "Experiments"): the simulator renders the sensors from the
// vehicle's true state, hands them to stack::FlightStack (the control cycle, which sees only
// sensor messages) and steps the vehicle with the stack's command toward the goal direction
// (+x). The simulator judges: collisions, interventions, encounters and metrics. A collision is an
// intervention (the paper's: the pilot overrides the commands): it is recorded, and the pilot
// carries the vehicle past the obstacle along the goal direction to the first point clear of every
// tree (or, when none is within pass_max_m, back along its path), where it starts again at rest
// with empty memories; the carried distance is not flown. In a bounded forest (a stem map or a
// world file) the flight starts at the west edge and, when it leaves the far edge, starts another
// crossing at a new lateral offset until the distance is flown.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thicket/core/camera.h"
#include "thicket/planning/planner.h"
#include "thicket/sim/faults.h"
#include "thicket/sim/quadrotor.h"
#include "thicket/sim/rover.h"
#include "thicket/sim/sensor_rig.h"
#include "thicket/sim/stack_link.h"
#include "thicket/sim/tree_encounters.h"
#include "thicket/stack/flight_stack.h"
#include "thicket/world/streaming_forest.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct FlightOptions {
  double distance_m = 1000.0;      // the flight ends when its progress reaches this
  double lost_after_s = 30.0;      // no new progress for this long: lost (an intervention)
  double control_rate_hz = 50.0;   // stack steps and vehicle steps
  double airframe_radius_m = 0.3;  // a sphere this big touching a tree is a collision
  double reset_back_m = 3.0;       // fallback: back along the path this far (see below)
  double pass_max_m = 15.0;        // the pilot carries the vehicle at most this far past
  double pass_clearance_m = 0.5;   // ... to where the airframe clears every tree by this
  double timeout_factor = 6.0;     // give up after distance / speed times this
  // Bounded forests: start and leave this far outside. Longer than the planner's 5 m
  // trajectories, so that a tree at the edge is planned around as one inside is (with 3 m, a
  // lone tree ahead was hit on every crossing).
  double crossing_margin_m = 8.0;
  FaultOptions faults;  // sim.faults: injected between the sensors and the stack
};

void describe(core::ConfigSchema& schema, const std::string& prefix, FlightOptions& opts);

// Where the trees are: an unbounded generated forest, or a fixed one with bounds.
class ForestSource {
 public:
  virtual ~ForestSource() = default;
  virtual const world::Forest& around(const core::Vec2& p_world) = 0;
  // The area crossings go through (bounded forests only).
  virtual bool bounded() const = 0;
  virtual world::Rect bounds() const = 0;
};

class StreamingForestSource : public ForestSource {
 public:
  explicit StreamingForestSource(world::StreamingForest forest) : forest_(std::move(forest)) {}
  const world::Forest& around(const core::Vec2& p) override { return forest_.around(p); }
  bool bounded() const override { return false; }
  world::Rect bounds() const override { return forest_.window(); }

 private:
  world::StreamingForest forest_;
};

class FixedForestSource : public ForestSource {
 public:
  FixedForestSource(world::Forest forest, world::Rect bounds)
      : forest_(std::move(forest)), bounds_(bounds) {}
  const world::Forest& around(const core::Vec2&) override { return forest_; }
  bool bounded() const override { return true; }
  world::Rect bounds() const override { return bounds_; }

 private:
  world::Forest forest_;
  world::Rect bounds_;
};

// The front sensor of a perception mode: at each perception instant it renders (or ray
// casts) what the vehicle sees from its true state and hands it to the stack as sensor
// messages (point sets, depth frames or front frames).
class FrontSensor {
 public:
  virtual ~FrontSensor() = default;
  virtual std::string name() const = 0;
  virtual void capture(const world::Forest& forest, const VehicleState& truth, double t_s,
                       StackLink& stack) = 0;
};

// The points of real obstacles within the front camera's field of view and range, as a
// perfect depth sensor would return them: rays through a grid of pixels, ground excluded
// (the paper's motion-capture validation with known obstacles), in the body frame.
struct KnownObstaclesOptions {
  double max_range_m = 10.0;  // obstacles farther than this are not seen
  int stride_px = 8;          // one ray every stride_px pixels in u and v
};

void describe(core::ConfigSchema& schema, const std::string& prefix, KnownObstaclesOptions& opts);

class KnownObstacles : public FrontSensor {
 public:
  KnownObstacles(const core::PinholeCamera& camera, const KnownObstaclesOptions& opts);
  std::string name() const override { return "known-obstacles"; }
  void capture(const world::Forest& forest, const VehicleState& truth, double t_s,
               StackLink& stack) override;

 private:
  core::PinholeCamera camera_;
  double max_range_m_;
  int stride_px_;
};

// Perception off: an empty point set at each perception instant, so that the planner chooses
// on the goal terms alone and flies straight on (the blind baseline of every plan).
class NoPerception : public FrontSensor {
 public:
  std::string name() const override { return "blind"; }
  void capture(const world::Forest&, const VehicleState&, double t_s, StackLink& stack) override {
    stack.add_points({t_s, {}});
  }
};

// The external pose the stack is given when it does not estimate its own: the truth, or a
// model of a pose sensor (e.g. one that drifts). reset(): the vehicle was put at `truth`.
class PoseSensor {
 public:
  virtual ~PoseSensor() = default;
  virtual core::Pose measure(const VehicleState& truth, double t_s) = 0;
  virtual void reset() {}
};

// Called when an intervention is recorded, before the vehicle is moved on: the contact with
// the forest it happened in and the time (for failure analysis). Its return value is stored
// with the intervention.
using InterventionCallback =
    std::function<std::string(const world::Forest& forest, const world::Contact& contact,
                              const core::Vec3& p_world, double t_s)>;

struct Intervention {
  double t_s = 0;
  double progress_m = 0;  // made good when it happened
  bool lost = false;      // no progress for lost_after_s, not a collision
  core::Vec3 p_world = core::Vec3::Zero();
  std::uint64_t stem_id = 0;
  world::ObstacleKind kind = world::ObstacleKind::kTrunk;
  std::string failure;  // the InterventionCallback's class of it ("" without one)
};

struct ReplanEvent {
  double t_s = 0;
  planning::PlanStatus status = planning::PlanStatus::kOk;
  int best = -1;
  double ms = 0;           // wall time of perception-free planning
  std::size_t points = 0;  // in the first memory
};

struct PoseSample {
  double t_s = 0;
  core::Pose T_world_body = core::Pose::Identity();           // true
  core::Pose T_world_body_estimate = core::Pose::Identity();  // the stack's
};

struct FlightResult {
  double progress_m = 0;      // made good along the goal direction (+x), added up over crossings
  double path_m = 0;          // path length flown
  double heading_away_s = 0;  // time more than 90 degrees off the goal heading
  double longest_heading_away_s = 0;  // the longest such stretch
  double time_s = 0;
  double wall_s = 0;
  bool timed_out = false;
  int crossings = 0;  // bounded forests: crossings started
  std::vector<Intervention> interventions;
  EncounterCounts encounters;
  std::vector<PoseSample> trajectory;  // at 10 Hz
  std::vector<ReplanEvent> replans;
  std::vector<double> perception_ms;             // wall time of each perception frame
  std::vector<double> perception_latency_s;      // capture to use of each (stack.latency)
  long frames_dropped = 0;                       // captured while perception was busy
  std::array<long, kFaultKinds> fault_bursts{};  // per FaultKind (sim.faults)
  long front_blank_frames = 0, sonar_spikes = 0, nonfinite_commands = 0;  // the stack's
  double gyro_disagrees_s = 0;   // time the stack reported its gyro at odds with the flow
  double odometry_ok_share = 0;  // of the stack's odometry updates, at the last step
  // Both per progress: progress / (interventions + 1) and interventions per km of progress.
  double mean_distance_between_interventions_m() const;
  double interventions_per_km() const;
  double replan_ms_quantile(double q) const;
  double perception_ms_quantile(double q) const;
};

enum class VehicleKind { kQuadrotor, kRover };

// The simulated vehicle (the stack's command moves it).
struct VehicleOptions {
  VehicleKind kind = VehicleKind::kQuadrotor;
  QuadrotorOptions quadrotor;
  RoverOptions rover;
};

// Called at every replan with the state of the flight, for pictures and progress.
struct ReplanView {
  double t_s;
  double progress_m;
  const core::Pose& T_world_body;
  // The plan and the stack (its memories, depth maps and odometry) when the stack runs in
  // this process; nullptr over ROS.
  const planning::PlanResult* plan;
  const stack::FlightStack* stack;
  bool perceived;  // a frame became points since the previous replan
};
using ReplanCallback = std::function<void(const ReplanView&)>;

struct FlightHooks {
  PoseSensor* pose = nullptr;  // external pose mode: nullptr gives the true pose
  ReplanCallback on_replan;
  InterventionCallback on_intervention;
  // Called after every perception frame with the true state (e.g. to record the camera's view).
  std::function<void(const VehicleState& truth, double t_s)> on_perceive;
  FlightRecorder* recorder = nullptr;  // sees every message, output and true state
};

// Flies the stack behind `link` (fed only sensor messages: the rig's IMU, sonar and downward
// frames, the front sensor's frames, and in external pose mode the pose sensor's readings)
// with the vehicle; the cruise speed is the stack's control.pursuit.max_speed_m_s (the rover
// is bounded by its own max_speed_m_s too), the flight height its stack.altitude.height_m.
FlightResult fly(ForestSource& forest, FrontSensor& front, SensorRig& rig, StackLink& link,
                 const FlightOptions& opts, const VehicleOptions& vehicle,
                 const EncounterOptions& encounters, std::uint64_t seed,
                 const FlightHooks& hooks = {});
// The same with `stack` in this process (an InProcessStack).
FlightResult fly(ForestSource& forest, FrontSensor& front, SensorRig& rig,
                 stack::FlightStack& stack, const FlightOptions& opts,
                 const VehicleOptions& vehicle, const EncounterOptions& encounters,
                 std::uint64_t seed, const FlightHooks& hooks = {});

}  // namespace thicket::sim
