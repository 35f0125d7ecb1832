// A closed-loop flight through the simulated forest (Dey, Shankar, Zeng et al., sec.
// "Validation of Modules" and "Experiments"): the vehicle flies toward the goal direction
// (+x) under the receding-horizon planner and pure pursuit; perception feeds obstacle points
// into one fading memory per interpretation and the planner replans at its period. A
// collision is an intervention (the paper's: the pilot overrides the commands): it is
// recorded, and the pilot carries the vehicle past the obstacle along the goal direction to
// the first point clear of every tree (or, when none is within pass_max_m, back along its
// path), where it starts again at rest with empty memories; the carried distance is not
// flown. In a bounded forest (a stem map or a world
// file) the flight starts at the west edge and, when it leaves the far edge, starts another
// crossing at a new lateral offset until the distance is flown.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "thicket/control/pure_pursuit.h"
#include "thicket/core/camera.h"
#include "thicket/planning/fading_memory.h"
#include "thicket/planning/planner.h"
#include "thicket/sim/quadrotor.h"
#include "thicket/sim/rover.h"
#include "thicket/sim/tree_encounters.h"
#include "thicket/world/streaming_forest.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct FlightOptions {
  double speed_m_s = 2.0;           // cruise speed (pure pursuit's bound)
  double distance_m = 1000.0;       // the flight ends when this far has been flown
  double flight_height_m = 1.5;     // height above the ground held by the altitude loop
  double control_rate_hz = 50.0;    // pure pursuit and vehicle steps
  double airframe_radius_m = 0.3;   // a sphere this big touching a tree is a collision
  double reset_back_m = 3.0;        // fallback: back along the path this far (see below)
  double pass_max_m = 15.0;         // the pilot carries the vehicle at most this far past
  double pass_clearance_m = 0.5;    // ... to where the airframe clears every tree by this
  double altitude_gain_1_s = 1.5;   // climb rate per m of height error
  double timeout_factor = 6.0;      // give up after distance / speed times this
  double crossing_margin_m = 3.0;   // bounded forests: start and leave this far outside
  double perception_rate_hz = 5.0;  // front camera frames turned into points per second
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

// What the vehicle perceives at a replan: obstacle points in the world frame, one list per
// interpretation (the flight keeps one memory per list).
class Perception {
 public:
  virtual ~Perception() = default;
  virtual std::string name() const = 0;
  virtual int interpretations() const = 0;
  // `state` is the vehicle's true state (its pose, and its velocity for a camera that needs
  // the frame before, e.g. for optical flow).
  virtual std::vector<std::vector<core::Vec3>> perceive(const world::Forest& forest,
                                                        const VehicleState& state) = 0;
};

// The points of real obstacles within the front camera's field of view and range, as a
// perfect depth sensor would return them: rays through a grid of pixels, ground excluded
// (the paper's motion-capture validation with known obstacles).
struct KnownObstaclesOptions {
  double max_range_m = 10.0;  // obstacles farther than this are not seen
  int stride_px = 8;          // one ray every stride_px pixels in u and v
};

void describe(core::ConfigSchema& schema, const std::string& prefix, KnownObstaclesOptions& opts);

class KnownObstacles : public Perception {
 public:
  KnownObstacles(const core::PinholeCamera& camera, const KnownObstaclesOptions& opts);
  std::string name() const override { return "known-obstacles"; }
  int interpretations() const override { return 1; }
  std::vector<std::vector<core::Vec3>> perceive(const world::Forest& forest,
                                                const VehicleState& state) override;

 private:
  core::PinholeCamera camera_;
  double max_range_m_;
  int stride_px_;
};

// Where the flight stack believes the body is: the simulator's pose, or an estimate such as
// the downward-camera odometry. Its world frame is the estimate's; reset() re-anchors it on the
// true pose (after an intervention the operator puts the vehicle back and restarts it).
class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  virtual std::string name() const = 0;
  // Called every control step with the true state at t_s (increasing).
  virtual void step(const world::Forest& forest, const VehicleState& truth, double t_s) = 0;
  virtual core::Pose T_world_body() const = 0;
  virtual void reset(const core::Pose& T_world_body) = 0;
};

class TruePose : public PoseEstimator {
 public:
  std::string name() const override { return "groundtruth"; }
  void step(const world::Forest&, const VehicleState& truth, double) override {
    T_ = truth.T_world_body;
  }
  core::Pose T_world_body() const override { return T_; }
  void reset(const core::Pose& T_world_body) override { T_ = T_world_body; }

 private:
  core::Pose T_ = core::Pose::Identity();
};

// Called when an intervention is recorded, before the vehicle is moved on: the contact with
// the forest it happened in and the time (for failure analysis). Its return value is stored
// with the intervention.
using InterventionCallback =
    std::function<std::string(const world::Forest& forest, const world::Contact& contact,
                              const core::Vec3& p_world, double t_s)>;

struct Intervention {
  double t_s = 0;
  double distance_m = 0;  // flown when it happened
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
  core::Pose T_world_body_estimate = core::Pose::Identity();  // the PoseEstimator's
};

struct FlightResult {
  double distance_m = 0;
  double time_s = 0;
  double wall_s = 0;
  bool timed_out = false;
  int crossings = 0;  // bounded forests: crossings started
  std::vector<Intervention> interventions;
  EncounterCounts encounters;
  std::vector<PoseSample> trajectory;  // at 10 Hz
  std::vector<ReplanEvent> replans;
  std::vector<double> perception_ms;  // wall time of each perception frame
  double mean_distance_between_interventions_m() const;
  double replan_ms_quantile(double q) const;
  double perception_ms_quantile(double q) const;
};

enum class VehicleKind { kQuadrotor, kRover };

struct FlightStackOptions {
  VehicleKind vehicle = VehicleKind::kQuadrotor;
  RoverOptions rover;
  planning::PlannerOptions planner;
  planning::FadingMemoryOptions memory;
  control::PurePursuitOptions pursuit;
  QuadrotorOptions quadrotor;
  EncounterOptions encounters;
};

// Called at every replan with the state of the flight, for pictures and progress.
struct ReplanView {
  double t_s;
  double distance_m;
  const core::Pose& T_world_body;
  const planning::PlanResult& plan;
  const std::vector<planning::FadingMemory>& memories;
  bool perceived;  // the perception ran just before this replan
};
using ReplanCallback = std::function<void(const ReplanView&)>;

struct FlightHooks {
  PoseEstimator* pose = nullptr;  // nullptr: the true pose
  ReplanCallback on_replan;
  InterventionCallback on_intervention;
  // Called after every perception frame with the true state (e.g. to record the camera's view).
  std::function<void(const VehicleState& truth, double t_s)> on_perceive;
};

// The rover ignores flight_height_m (it stays on the ground) and is bounded by its own
// max_speed_m_s.
FlightResult fly(ForestSource& forest, Perception& perception,
                 const planning::TrajectoryLibrary& library, const FlightOptions& opts,
                 const FlightStackOptions& stack, std::uint64_t seed,
                 const FlightHooks& hooks = {});

}  // namespace thicket::sim
