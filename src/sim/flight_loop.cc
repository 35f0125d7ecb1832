#include "thicket/sim/flight_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::sim {

void describe(core::ConfigSchema& s, const std::string& p, FlightOptions& o) {
  s.add(p + ".speed_m_s", &o.speed_m_s, "m/s", "cruise speed").min(0, true).max(10);
  s.add(p + ".distance_m", &o.distance_m, "m", "the flight ends when this far has been flown")
      .min(0, true);
  s.add(p + ".flight_height_m", &o.flight_height_m, "m", "height above the ground held").min(0.3);
  s.add(p + ".control_rate_hz", &o.control_rate_hz, "Hz", "pure pursuit and vehicle step rate")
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
  s.add(p + ".altitude_gain_1_s", &o.altitude_gain_1_s, "1/s", "climb rate per m of height error")
      .min(0);
  s.add(p + ".timeout_factor", &o.timeout_factor, "", "give up after distance / speed times this")
      .min(1);
  s.add(p + ".crossing_margin_m", &o.crossing_margin_m, "m",
        "bounded forests: crossings start and end this far outside")
      .min(0);
  s.add(p + ".perception_rate_hz", &o.perception_rate_hz, "Hz",
        "front camera frames turned into obstacle points per second")
      .min(1)
      .max(60);
}

double FlightResult::mean_distance_between_interventions_m() const {
  return distance_m / static_cast<double>(interventions.size() + 1);
}

namespace {

double quantile(std::vector<double> ms, double q) {
  if (ms.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (ms.size() - 1) + 0.5);
  std::nth_element(ms.begin(), ms.begin() + k, ms.end());
  return ms[k];
}

}  // namespace

double FlightResult::replan_ms_quantile(double q) const {
  std::vector<double> ms;
  for (const auto& r : replans) ms.push_back(r.ms);
  return quantile(std::move(ms), q);
}

double FlightResult::perception_ms_quantile(double q) const { return quantile(perception_ms, q); }

void describe(core::ConfigSchema& s, const std::string& p, KnownObstaclesOptions& o) {
  s.add(p + ".max_range_m", &o.max_range_m, "m", "obstacles farther than this are not seen")
      .min(0.5);
  s.add(p + ".stride_px", &o.stride_px, "px", "one ray every stride_px pixels in u and v")
      .min(1)
      .max(64);
}

KnownObstacles::KnownObstacles(const core::PinholeCamera& camera, const KnownObstaclesOptions& o)
    : camera_(camera), max_range_m_(o.max_range_m), stride_px_(std::max(1, o.stride_px)) {}

std::vector<std::vector<core::Vec3>> KnownObstacles::perceive(const world::Forest& forest,
                                                              const VehicleState& state) {
  const core::Pose T_world_camera = state.T_world_body * camera_.T_body_camera();
  world::RayFilter filter;
  filter.skip_ground = true;
  std::vector<core::Vec3> points;
  for (int v = stride_px_ / 2; v < camera_.height(); v += stride_px_) {
    for (int u = stride_px_ / 2; u < camera_.width(); u += stride_px_) {
      const core::Vec3 d = T_world_camera.linear() * camera_.direction({u + 0.5, v + 0.5});
      const core::Ray ray{T_world_camera.translation(), d.normalized()};
      if (const auto hit = forest.ray_cast(ray, max_range_m_, filter)) points.push_back(hit->point);
    }
  }
  return {points};
}

namespace {

struct PathPoint {
  core::Vec3 p;
  double distance_m;
};

core::Pose level_pose(const core::Vec3& p, double yaw_rad) {
  return core::pose_from_xyz_ypr(p, yaw_rad, 0.0, 0.0);
}

// The quadrotor or the rover, re-made where an intervention puts it back (neither is
// assignable).
class Vehicle {
 public:
  Vehicle(const FlightStackOptions& stack, const world::Ground& ground)
      : stack_(stack), ground_(ground) {}
  void place(const core::Vec3& p, double speed_m_s) {
    if (stack_.vehicle == VehicleKind::kRover) {
      rover_.emplace(stack_.rover, ground_, level_pose(p, 0.0));
    } else {
      quad_.emplace(stack_.quadrotor, level_pose(p, 0.0), speed_m_s * core::Vec3::UnitX());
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
  bool flies() const { return !rover_; }

 private:
  const FlightStackOptions& stack_;
  const world::Ground& ground_;
  std::optional<Quadrotor> quad_;
  std::optional<Rover> rover_;
};

}  // namespace

FlightResult fly(ForestSource& forest, Perception& perception,
                 const planning::TrajectoryLibrary& library, const FlightOptions& o,
                 const FlightStackOptions& stack, std::uint64_t seed, const FlightHooks& hooks) {
  if (library.size() == 0) throw core::InputError("flight: the trajectory library is empty");
  const auto wall0 = std::chrono::steady_clock::now();
  core::Rng rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1.0 / o.control_rate_hz;
  auto every = [&](double period_s) {
    return std::max(1L, std::lround(period_s * o.control_rate_hz));
  };
  const long replan_every = every(stack.planner.replan_period_s);
  const long perceive_every = every(1.0 / o.perception_rate_hz);
  const bool rover = stack.vehicle == VehicleKind::kRover;
  const double speed_m_s = rover ? std::min(o.speed_m_s, stack.rover.max_speed_m_s) : o.speed_m_s;
  const planning::RecedingHorizonPlanner planner(library, stack.planner);
  auto pursuit_opts = stack.pursuit;
  pursuit_opts.max_speed_m_s = speed_m_s;
  control::PurePursuit pursuit(pursuit_opts);
  std::vector<planning::FadingMemory> memories(
      static_cast<std::size_t>(std::max(1, perception.interpretations())),
      planning::FadingMemory(stack.memory));
  TreeEncounters encounters(stack.encounters);
  TruePose true_pose;
  PoseEstimator& pose = hooks.pose ? *hooks.pose : true_pose;
  FlightResult result;

  // One ground for the whole flight (a streaming forest's windows share it).
  const world::Ground ground = forest.around({0.0, 0.0}).ground();
  auto height_at = [&](const core::Vec2& xy) {
    return ground.height(xy.x(), xy.y()) + o.flight_height_m;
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

  Vehicle vehicle(stack, ground);
  auto restart_at = [&](const core::Vec3& p, double speed) {
    vehicle.place(p, speed);
    pose.reset(vehicle.state().T_world_body);
    for (auto& m : memories) m.clear();
    pursuit.clear();
  };
  core::Vec3 start = crossing_start();
  planning::Goal goal{start, core::Vec3::UnitX()};
  restart_at(start, speed_m_s);
  std::vector<PathPoint> path{{start, 0.0}};
  double t = 0;
  const double t_max = o.timeout_factor * o.distance_m / speed_m_s;
  bool perceived = false;

  for (long k = 0; result.distance_m < o.distance_m; ++k) {
    if (t > t_max) {
      result.timed_out = true;
      break;
    }
    const VehicleState& truth = vehicle.state();
    const core::Vec3 p = truth.T_world_body.translation();
    const world::Forest& f = forest.around(p.head<2>());
    pose.step(f, truth, t);
    const core::Pose T = pose.T_world_body();  // what the flight stack believes
    if (result.trajectory.empty() || t - result.trajectory.back().t_s >= 0.1 - 1e-9) {
      result.trajectory.push_back({t, truth.T_world_body, T});
    }
    if (k % perceive_every == 0) {
      const auto tic = std::chrono::steady_clock::now();
      auto points = perception.perceive(f, truth);
      result.perception_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic)
              .count());
      // Points were seen from the true pose; the stack places them from its estimate.
      const core::Pose T_estimate_world = T * truth.T_world_body.inverse();
      for (std::size_t i = 0; i < memories.size() && i < points.size(); ++i) {
        if (hooks.pose) {
          for (auto& q : points[i]) q = T_estimate_world * q;
        }
        memories[i].add(points[i], t);
      }
      if (hooks.on_perceive) hooks.on_perceive(truth, t);
      perceived = true;
    }
    if (k % replan_every == 0) {
      std::vector<const planning::FadingMemory*> ptrs;
      for (auto& m : memories) {
        m.update(t);
        ptrs.push_back(&m);
      }
      const auto tic = std::chrono::steady_clock::now();
      const planning::PlanResult plan = planner.plan(ptrs, T, goal);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic).count();
      if (plan.ok()) {
        pursuit.set_path(plan.path_local);
      } else {
        // Blocked: turn toward the goal line's side, so that the turn also heads home.
        pursuit.set_blocked(T.translation().y() > goal.origin_local.y() ? -1 : 1);
      }
      result.replans.push_back({t, plan.status, plan.best, ms, memories[0].size()});
      if (hooks.on_replan) hooks.on_replan({t, result.distance_m, T, plan, memories, perceived});
      perceived = false;
    }
    core::MotionCommand cmd = pursuit.command(T, t);
    // Height is held on the true height above the ground (the sonar's job on the vehicle).
    cmd.setpoint.z() =
        std::clamp(o.altitude_gain_1_s * (height_at(p.head<2>()) - p.z()), -1.0, 1.0);
    vehicle.step(cmd, dt, rng);
    t += dt;

    const core::Vec3 q = vehicle.state().T_world_body.translation();
    result.distance_m += (q - p).head<2>().norm();
    if ((q - path.back().p).head<2>().norm() >= 0.1) path.push_back({q, result.distance_m});
    const world::Forest& fq = forest.around(q.head<2>());
    encounters.observe(fq, q);
    if (const auto contact = fq.sphere_collision(q, o.airframe_radius_m)) {
      Intervention iv{t, result.distance_m, q, contact->obstacle_id, contact->kind, ""};
      if (hooks.on_intervention) iv.failure = hooks.on_intervention(fq, *contact, q, t);
      result.interventions.push_back(iv);
      encounters.hit(fq, contact->obstacle_id);
      // The pilot carries it past the obstacle along the goal direction, to a clear point.
      const double clear_m = o.airframe_radius_m + o.pass_clearance_m;
      auto clear = [&](const core::Vec3& c) {
        return forest.around(c.head<2>()).nearest(c, 3.0).distance_m > clear_m;
      };
      std::optional<core::Vec3> past;
      for (double a = 0.25; a <= o.pass_max_m && !past; a += 0.25) {
        core::Vec3 c = q + a * goal.direction_local;
        c.z() = height_at(c.head<2>());
        if (clear(c)) past = c;
      }
      core::Vec3 back = path.front().p;
      if (past) {
        back = *past;
      } else {  // nothing clear ahead: back along the path, reset_back_m behind
        for (auto it = path.rbegin(); it != path.rend(); ++it) {
          if (result.distance_m - it->distance_m < o.reset_back_m) continue;
          if (clear(it->p)) {
            back = it->p;
            break;
          }
        }
      }
      back.z() = height_at(back.head<2>());
      restart_at(back, 0.0);
      path.push_back({back, result.distance_m});
      continue;
    }
    if (forest.bounded() && q.x() > forest.bounds().max_x + o.crossing_margin_m) {
      start = crossing_start();
      goal.origin_local = start;
      restart_at(start, speed_m_s);
      path = {{start, result.distance_m}};
    }
  }
  result.time_s = t;
  result.encounters = encounters.counts();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace thicket::sim
