#include "thicket/sim/flight_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/statistics.h"
#include "thicket/sim/failure_analysis.h"

namespace thicket::sim {

void describe(core::ConfigSchema& s, const std::string& p, FlightOptions& o) {
  s.add(p + ".distance_m", &o.distance_m, "m",
        "the flight ends when its progress along the goal direction reaches this")
      .min(0, true)
      .max(1e7);
  s.add(p + ".lost_after_s", &o.lost_after_s, "s",
        "no new progress toward the goal for this long: lost, the pilot brings it back "
        "(an intervention of class lost)")
      .min(1)
      .max(3600);
  s.add(p + ".control_rate_hz", &o.control_rate_hz, "Hz", "flight stack and vehicle step rate")
      .min(5)
      .max(1000);
  s.add(p + ".airframe_radius_m", &o.airframe_radius_m, "m",
        "a sphere this big touching a tree is a collision")
      .min(0.05);
  s.add(p + ".reset_back_m", &o.reset_back_m, "m",
        "after a collision with nothing clear ahead, back along the path this far")
      .min(0.5);
  s.add(p + ".pass_max_m", &o.pass_max_m, "m",
        "after a collision the pilot carries the vehicle at most this far past the obstacle")
      .min(0);
  s.add(p + ".pass_clearance_m", &o.pass_clearance_m, "m",
        "... to the first point where the airframe clears every tree by this")
      .min(0);
  s.add(p + ".timeout_factor", &o.timeout_factor, "", "give up after distance / speed times this")
      .min(1);
  s.add(p + ".crossing_margin_m", &o.crossing_margin_m, "m",
        "bounded forests: crossings start and end this far outside (more than the planner's "
        "trajectories, so that a tree at the edge is seen in time)")
      .min(0);
}

double FlightResult::mean_distance_between_interventions_m() const {
  return progress_m / static_cast<double>(interventions.size() + 1);
}

double FlightResult::interventions_per_km() const {
  return progress_m > 0 ? 1000.0 * static_cast<double>(interventions.size()) / progress_m : 0.0;
}

double FlightResult::replan_ms_quantile(double q) const {
  std::vector<double> ms;
  for (const auto& r : replans) ms.push_back(r.ms);
  return core::quantile(std::move(ms), q);
}

double FlightResult::perception_ms_quantile(double q) const {
  return core::quantile(perception_ms, q);
}

void describe(core::ConfigSchema& s, const std::string& p, KnownObstaclesOptions& o) {
  s.add(p + ".max_range_m", &o.max_range_m, "m", "obstacles farther than this are not seen")
      .min(0.5);
  s.add(p + ".stride_px", &o.stride_px, "px", "one ray every stride_px pixels in u and v")
      .min(1)
      .max(64);
}

KnownObstacles::KnownObstacles(const core::PinholeCamera& camera, const KnownObstaclesOptions& o)
    : camera_(camera), max_range_m_(o.max_range_m), stride_px_(std::max(1, o.stride_px)) {}

void KnownObstacles::capture(const world::Forest& forest, const VehicleState& truth, double t_s,
                             StackLink& stack) {
  const core::Pose T_world_camera = truth.T_world_body * camera_.T_body_camera();
  const core::Pose T_body_world = truth.T_world_body.inverse();
  world::RayFilter filter;
  filter.skip_ground = true;
  core::PointSet points;
  points.t_s = t_s;
  for (int v = stride_px_ / 2; v < camera_.height(); v += stride_px_) {
    for (int u = stride_px_ / 2; u < camera_.width(); u += stride_px_) {
      const core::Vec3 d = T_world_camera.linear() * camera_.direction({u + 0.5, v + 0.5});
      const core::Ray ray{T_world_camera.translation(), d.normalized()};
      if (const auto hit = forest.ray_cast(ray, max_range_m_, filter)) {
        points.p_body.push_back(T_body_world * hit->point);
      }
    }
  }
  stack.add_points(points);
}

namespace {

struct PathPoint {
  core::Vec3 p;
  double path_m;
};

core::Pose level_pose(const core::Vec3& p, double yaw_rad) {
  return core::pose_from_xyz_ypr(p, yaw_rad, 0.0, 0.0);
}

// The quadrotor or the rover, re-made where an intervention puts it back (neither is
// assignable).
class Vehicle {
 public:
  Vehicle(const VehicleOptions& opts, const world::Ground& ground) : opts_(opts), ground_(ground) {}
  void place(const core::Vec3& p, double speed_m_s) {
    if (opts_.kind == VehicleKind::kRover) {
      rover_.emplace(opts_.rover, ground_, level_pose(p, 0.0));
    } else {
      quad_.emplace(opts_.quadrotor, level_pose(p, 0.0), speed_m_s * core::Vec3::UnitX());
    }
  }
  const VehicleState& state() const { return rover_ ? rover_->state() : quad_->state(); }
  void step(const core::MotionCommand& cmd, double dt, core::Rng& rng) {
    if (rover_) {
      rover_->step(cmd, dt, rng);
    } else {
      quad_->step(cmd, dt, rng);
    }
  }

 private:
  const VehicleOptions& opts_;
  const world::Ground& ground_;
  std::optional<Quadrotor> quad_;
  std::optional<Rover> rover_;
};

// Progress along the goal direction, heading-away time, and the farthest point of the current
// crossing (where a lost vehicle is brought back to) with when it was reached.
class ProgressJudge {
 public:
  ProgressJudge(const core::Vec3& goal_direction, FlightResult& result)
      : goal_xy_(goal_direction.head<2>().normalized()), result_(result) {}
  void restart_crossing(const core::Vec3& start, double t_s) {
    crossing_m_ = best_m_ = 0;
    best_p_ = start;
    t_best_s_ = t_s;
  }
  // The vehicle was put back by the pilot: progress is judged afresh from now.
  void put_back(double t_s) {
    t_best_s_ = t_s;
    away_s_ = 0;
  }
  void observe(const core::Vec3& p, const core::Vec3& q, const core::Vec3& heading, double t_s,
               double dt_s) {
    result_.path_m += (q - p).head<2>().norm();
    const double dp = (q - p).head<2>().dot(goal_xy_);
    result_.progress_m += dp;
    crossing_m_ += dp;
    if (crossing_m_ > best_m_ + 0.5) {
      best_m_ = crossing_m_;
      best_p_ = q;
      t_best_s_ = t_s;
    }
    if (heading.head<2>().dot(goal_xy_) < 0) {
      away_s_ += dt_s;
      result_.heading_away_s += dt_s;
      result_.longest_heading_away_s = std::max(result_.longest_heading_away_s, away_s_);
    } else {
      away_s_ = 0;
    }
  }
  bool lost(double t_s, double lost_after_s) const { return t_s - t_best_s_ > lost_after_s; }
  // Back to the farthest point: the progress lost since is given back with the position.
  core::Vec3 bring_back() {
    result_.progress_m -= crossing_m_ - best_m_;
    crossing_m_ = best_m_;
    return best_p_;
  }

 private:
  const core::Vec2 goal_xy_;
  FlightResult& result_;
  double crossing_m_ = 0, best_m_ = 0, t_best_s_ = 0, away_s_ = 0;
  core::Vec3 best_p_ = core::Vec3::Zero();
};

// After a collision at q, the pilot carries the vehicle past the obstacle along the goal
// direction to the first clear point (within pass_max_m), else back along its path.
// Points ahead are tested at height_at(xy).
core::Vec3 carried_past(ForestSource& forest, const FlightOptions& o, const core::Vec3& q,
                        const core::Vec3& goal_direction, const std::vector<PathPoint>& path,
                        double path_m, const std::function<double(const core::Vec2&)>& height_at) {
  const double clear_m = o.airframe_radius_m + o.pass_clearance_m;
  auto clear = [&](const core::Vec3& c) {
    return forest.around(c.head<2>()).nearest(c, 3.0).distance_m > clear_m;
  };
  for (double a = 0.25; a <= o.pass_max_m; a += 0.25) {
    core::Vec3 c = q + a * goal_direction;
    c.z() = height_at(c.head<2>());
    if (clear(c)) return c;
  }
  for (auto it = path.rbegin(); it != path.rend(); ++it) {  // reset_back_m behind
    if (path_m - it->path_m >= o.reset_back_m && clear(it->p)) return it->p;
  }
  return path.front().p;
}

}  // namespace

FlightResult fly(ForestSource& forest, FrontSensor& front, SensorRig& rig,
                 stack::FlightStack& stack, const FlightOptions& o,
                 const VehicleOptions& vehicle_opts, const EncounterOptions& encounter_opts,
                 std::uint64_t seed, const FlightHooks& hooks) {
  InProcessStack link(stack);
  return fly(forest, front, rig, link, o, vehicle_opts, encounter_opts, seed, hooks);
}

FlightResult fly(ForestSource& forest, FrontSensor& front, SensorRig& rig, StackLink& direct,
                 const FlightOptions& o, const VehicleOptions& vehicle_opts,
                 const EncounterOptions& encounter_opts, std::uint64_t seed,
                 const FlightHooks& hooks) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::optional<RecordedLink> recorded;
  if (hooks.recorder) recorded.emplace(direct, *hooks.recorder);
  StackLink& seen = recorded ? static_cast<StackLink&>(*recorded) : direct;
  // Faults between the sensors and the stack (a recording holds what the stack was given).
  std::optional<FaultyLink> faulty;
  if (any_fault(o.faults)) faulty.emplace(seen, o.faults, seed);
  StackLink& stack = faulty ? static_cast<StackLink&>(*faulty) : seen;
  core::Rng rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1.0 / o.control_rate_hz;
  const auto& so = stack.options();
  const long perceive_every = std::max(1L, std::lround(o.control_rate_hz / so.perception_rate_hz));
  const double speed_m_s = so.pursuit.max_speed_m_s;
  const bool external_pose = so.pose == stack::PoseSource::kExternal;
  TreeEncounters encounters(encounter_opts);
  FlightResult result;
  bool perceived_since_replan = false;  // with latency, points arrive between replans

  // One ground for the whole flight (a streaming forest's windows share it).
  const world::Ground ground = forest.around({0.0, 0.0}).ground();
  const std::function<double(const core::Vec2&)> height_at = [&](const core::Vec2& xy) {
    return ground.height(xy.x(), xy.y()) + so.altitude.height_m;
  };
  // A crossing's start: west of a bounded forest at a random lateral offset, else the origin.
  auto crossing_start = [&]() {
    core::Vec2 xy(0.0, 0.0);
    if (forest.bounded()) {
      const world::Rect b = forest.bounds();
      xy = {b.min_x - o.crossing_margin_m, b.min_y + (0.1 + 0.8 * unit(rng)) * (b.max_y - b.min_y)};
    }
    ++result.crossings;
    // Not in a tree: sideways in growing steps until the airframe is well clear.
    const double clear_m = o.airframe_radius_m + 0.5;
    for (int i = 1; i < 40; ++i) {
      const core::Vec3 p(xy.x(), xy.y(), height_at(xy));
      if (forest.around(xy).nearest(p, 3.0).distance_m > clear_m) break;
      xy.y() += (i % 2 ? 1.0 : -1.0) * 0.5 * i;
    }
    return core::Vec3(xy.x(), xy.y(), height_at(xy));
  };

  Vehicle vehicle(vehicle_opts, ground);
  // The operator puts the vehicle at p and restarts the stack there.
  double t = 0;
  auto restart_at = [&](const core::Vec3& p, double speed) {
    vehicle.place(p, speed);
    stack.reset(vehicle.state().T_world_body, t);
    rig.restart();
    if (hooks.pose) hooks.pose->reset();
  };
  core::Vec3 start = crossing_start();
  planning::Goal goal{start, core::Vec3::UnitX()};
  stack.set_goal(goal, t);
  if (const auto at_rest = rig.at_rest(level_pose(start, 0.0)); !at_rest.empty()) {
    stack.calibrate_gyro(at_rest, t);
  }
  restart_at(start, speed_m_s);
  std::vector<PathPoint> path{{start, 0.0}};
  const double t_max = o.timeout_factor * o.distance_m / speed_m_s;

  ProgressJudge progress(goal.direction_local, result);
  progress.restart_crossing(start, t);
  for (long k = 0; result.progress_m < o.distance_m; ++k) {
    if (t > t_max) {
      result.timed_out = true;
      break;
    }
    // The sensors up to t, then the stack's command for t.
    const VehicleState& truth = vehicle.state();
    const core::Vec3 p = truth.T_world_body.translation();
    const world::Forest& f = forest.around(p.head<2>());
    if (hooks.recorder) hooks.recorder->truth(t, truth);
    rig.step(f, truth, t, stack);
    if (external_pose) {
      stack.add_pose({t, hooks.pose ? hooks.pose->measure(truth, t) : truth.T_world_body});
    }
    const bool perceive = k % perceive_every == 0;
    if (perceive) {
      front.capture(f, truth, t, stack);
      if (hooks.on_perceive) hooks.on_perceive(truth, t);
    }
    const stack::StackOutput out = stack.step(t);
    const core::Pose T = stack.T_world_body_estimate();  // what the flight stack believes
    if (result.trajectory.empty() || t - result.trajectory.back().t_s >= 0.1 - 1e-9) {
      result.trajectory.push_back({t, truth.T_world_body, T});
    }
    perceived_since_replan = perceived_since_replan || out.status.perceived;
    if (out.status.perceived) {
      result.perception_ms.push_back(out.status.perception_ms);
      result.perception_latency_s.push_back(out.status.perception_latency_s);
    }
    result.frames_dropped = out.status.frames_dropped;
    result.front_blank_frames = out.status.front_blank_frames;
    result.sonar_spikes = out.status.sonar_spikes;
    result.nonfinite_commands = out.status.nonfinite_commands;
    if (out.status.gyro_disagrees) result.gyro_disagrees_s += dt;
    result.odometry_ok_share = out.status.odometry_ok_share;
    if (out.status.replanned) {
      result.replans.push_back(
          {t, out.status.plan, out.status.best, out.status.replan_ms, out.status.memory_points});
      if (hooks.on_replan) {
        const stack::FlightStack* local = stack.local();
        hooks.on_replan({t, result.progress_m, T, local ? &local->last_plan() : nullptr, local,
                         perceived_since_replan});
      }
      perceived_since_replan = false;
    }
    vehicle.step(out.command, dt, rng);
    t += dt;

    const core::Vec3 q = vehicle.state().T_world_body.translation();
    progress.observe(p, q, vehicle.state().T_world_body.linear().col(0), t, dt);
    if ((q - path.back().p).head<2>().norm() >= 0.1) path.push_back({q, result.path_m});
    const world::Forest& fq = forest.around(q.head<2>());
    encounters.observe(fq, q);
    if (const auto contact = fq.sphere_collision(q, o.airframe_radius_m)) {
      Intervention iv{t, result.progress_m, false, q, contact->obstacle_id, contact->kind, ""};
      if (hooks.on_intervention) iv.failure = hooks.on_intervention(fq, *contact, q, t);
      result.interventions.push_back(iv);
      encounters.hit(fq, contact->obstacle_id);
      core::Vec3 back =
          carried_past(forest, o, q, goal.direction_local, path, result.path_m, height_at);
      back.z() = height_at(back.head<2>());
      restart_at(back, 0.0);
      path.push_back({back, result.path_m});
      progress.put_back(t);
      continue;
    }
    if (progress.lost(t, o.lost_after_s)) {
      // Lost: the pilot brings it back to where it was farthest along, facing the goal.
      Intervention iv{t,
                      result.progress_m,
                      true,
                      q,
                      0,
                      world::ObstacleKind::kTrunk,
                      failure_name(FailureKind::kLost)};
      result.interventions.push_back(iv);
      core::Vec3 back = progress.bring_back();
      back.z() = height_at(back.head<2>());
      restart_at(back, 0.0);
      path.push_back({back, result.path_m});
      progress.put_back(t);
      continue;
    }
    if (forest.bounded() && q.x() > forest.bounds().max_x + o.crossing_margin_m) {
      start = crossing_start();
      goal.origin_local = start;
      stack.set_goal(goal, t);
      restart_at(start, speed_m_s);
      path = {{start, result.path_m}};
      progress.restart_crossing(start, t);
    }
  }
  result.time_s = t;
  if (faulty) {
    for (int k = 0; k < kFaultKinds; ++k) {
      result.fault_bursts[k] = faulty->schedule().bursts(static_cast<FaultKind>(k));
    }
  }
  if (hooks.recorder) hooks.recorder->finish();
  result.encounters = encounters.counts();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace thicket::sim
