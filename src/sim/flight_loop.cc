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
        "after a collision, back along the path this far")
      .min(0.5);
  s.add(p + ".altitude_gain_1_s", &o.altitude_gain_1_s, "1/s", "climb rate per m of height error")
      .min(0);
  s.add(p + ".timeout_factor", &o.timeout_factor, "", "give up after distance / speed times this")
      .min(1);
  s.add(p + ".crossing_margin_m", &o.crossing_margin_m, "m",
        "bounded forests: crossings start and end this far outside")
      .min(0);
}

double FlightResult::mean_distance_between_interventions_m() const {
  return distance_m / static_cast<double>(interventions.size() + 1);
}

double FlightResult::replan_ms_quantile(double q) const {
  if (replans.empty()) return 0.0;
  std::vector<double> ms;
  for (const auto& r : replans) ms.push_back(r.ms);
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (ms.size() - 1) + 0.5);
  std::nth_element(ms.begin(), ms.begin() + k, ms.end());
  return ms[k];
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

}  // namespace

FlightResult fly(ForestSource& forest, Perception& perception,
                 const planning::TrajectoryLibrary& library, const FlightOptions& o,
                 const FlightStackOptions& stack, std::uint64_t seed,
                 const ReplanCallback& on_replan) {
  if (library.size() == 0) throw core::InputError("flight: the trajectory library is empty");
  const auto wall0 = std::chrono::steady_clock::now();
  core::Rng rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double dt = 1.0 / o.control_rate_hz;
  const int replan_every =
      std::max(1, static_cast<int>(std::lround(stack.planner.replan_period_s * o.control_rate_hz)));
  const planning::RecedingHorizonPlanner planner(library, stack.planner);
  auto pursuit_opts = stack.pursuit;
  pursuit_opts.max_speed_m_s = o.speed_m_s;
  control::PurePursuit pursuit(pursuit_opts);
  std::vector<planning::FadingMemory> memories(
      static_cast<std::size_t>(std::max(1, perception.interpretations())),
      planning::FadingMemory(stack.memory));
  TreeEncounters encounters(stack.encounters);
  FlightResult result;

  auto height_at = [&](const core::Vec2& xy) {
    return forest.around(xy).ground().height(xy.x(), xy.y()) + o.flight_height_m;
  };
  // A crossing's start: west of a bounded forest at a random lateral offset, else the origin.
  auto crossing_start = [&]() {
    core::Vec2 xy(0.0, 0.0);
    if (forest.bounded()) {
      const world::Rect b = forest.bounds();
      xy = {b.min_x - o.crossing_margin_m, b.min_y + (0.1 + 0.8 * unit(rng)) * (b.max_y - b.min_y)};
    }
    ++result.crossings;
    return core::Vec3(xy.x(), xy.y(), height_at(xy));
  };

  core::Vec3 start = crossing_start();
  planning::Goal goal{start, core::Vec3::UnitX()};
  std::optional<Quadrotor> vehicle;  // re-made where an intervention puts it back
  vehicle.emplace(stack.quadrotor, level_pose(start, 0.0), o.speed_m_s * core::Vec3::UnitX());
  Quadrotor* quad = &*vehicle;
  std::vector<PathPoint> path{{start, 0.0}};
  double t = 0;
  const double t_max = o.timeout_factor * o.distance_m / o.speed_m_s;
  auto restart_at = [&](const core::Vec3& p, double speed) {
    vehicle.emplace(stack.quadrotor, level_pose(p, 0.0), speed * core::Vec3::UnitX());
    quad = &*vehicle;
    for (auto& m : memories) m.clear();
    pursuit.clear();
  };

  for (long k = 0; result.distance_m < o.distance_m; ++k) {
    if (t > t_max) {
      result.timed_out = true;
      break;
    }
    const core::Pose T = quad->state().T_world_body;
    const core::Vec3 p = T.translation();
    const world::Forest& f = forest.around(p.head<2>());
    if (k % replan_every == 0) {
      auto points = perception.perceive(f, quad->state());
      std::vector<const planning::FadingMemory*> ptrs;
      for (std::size_t i = 0; i < memories.size(); ++i) {
        if (i < points.size()) memories[i].add(points[i], t);
        memories[i].update(t);
        ptrs.push_back(&memories[i]);
      }
      const auto tic = std::chrono::steady_clock::now();
      const planning::PlanResult plan = planner.plan(ptrs, T, goal);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic).count();
      if (plan.ok()) {
        pursuit.set_path(plan.path_local);
      } else {
        // Blocked: turn toward the goal line's side, so that the turn also heads home.
        pursuit.set_blocked(p.y() > goal.origin_local.y() ? -1 : 1);
      }
      result.replans.push_back({t, plan.status, plan.best, ms, memories[0].size()});
      if (on_replan) on_replan({t, result.distance_m, T, plan, memories});
    }
    core::MotionCommand cmd = pursuit.command(T, t);
    cmd.setpoint.z() =
        std::clamp(o.altitude_gain_1_s * (height_at(p.head<2>()) - p.z()), -1.0, 1.0);
    quad->step(cmd, dt, rng);
    t += dt;

    const core::Vec3 q = quad->state().T_world_body.translation();
    result.distance_m += (q - p).head<2>().norm();
    if ((q - path.back().p).head<2>().norm() >= 0.1) path.push_back({q, result.distance_m});
    if (result.trajectory.empty() || t - result.trajectory.back().t_s >= 0.1 - 1e-9) {
      result.trajectory.push_back({t, quad->state().T_world_body});
    }
    const world::Forest& fq = forest.around(q.head<2>());
    encounters.observe(fq, q);
    if (const auto contact = fq.sphere_collision(q, o.airframe_radius_m)) {
      result.interventions.push_back(
          {t, result.distance_m, q, contact->obstacle_id, contact->kind});
      encounters.hit(fq, contact->obstacle_id);
      // Put back on the path, reset_back_m behind, at a point clear of every tree.
      core::Vec3 back = path.front().p;
      for (auto it = path.rbegin(); it != path.rend(); ++it) {
        if (result.distance_m - it->distance_m < o.reset_back_m) continue;
        if (fq.nearest(it->p, 3.0).distance_m > o.airframe_radius_m + 0.5) {
          back = it->p;
          break;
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
      restart_at(start, o.speed_m_s);
      path = {{start, result.distance_m}};
    }
  }
  result.time_s = t;
  result.encounters = encounters.counts();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result;
}

}  // namespace thicket::sim
