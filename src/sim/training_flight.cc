#include "thicket/sim/training_flight.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::sim {

void describe(core::ConfigSchema& s, const std::string& p, TrainingFlightOptions& o) {
  s.add(p + ".speed_min_m_s", &o.speed_min_m_s, "m/s", "slowest forward speed of a flight")
      .min(0, true);
  s.add(p + ".speed_max_m_s", &o.speed_max_m_s, "m/s", "fastest forward speed of a flight")
      .min(0, true);
  s.add(p + ".height_min_m", &o.height_min_m, "m", "lowest flight height above the ground")
      .min(0.2);
  s.add(p + ".height_max_m", &o.height_max_m, "m", "highest flight height above the ground")
      .min(0.2);
  s.add(p + ".camera_rate_hz", &o.camera_rate_hz, "Hz", "front camera rate (pair spacing in time)")
      .min(1);
  s.add(p + ".frame_spacing_m", &o.frame_spacing_m, "m", "distance flown between saved pairs")
      .min(0.1);
  s.add(p + ".clearance_m", &o.clearance_m, "m", "no saved pose is nearer to a tree").min(0);
  s.add(p + ".avoid_radius_m", &o.avoid_radius_m, "m", "trees nearer than this push away").min(0.5);
  s.add(p + ".wander_rate_dps", &o.wander_rate_dps, "deg/s", "std dev of the random heading rate")
      .min(0);
  s.add(p + ".max_pitch_deg", &o.max_pitch_deg, "deg", "nose-down tilt at the fastest speed")
      .min(0)
      .max(30);
  s.add(p + ".max_roll_deg", &o.max_roll_deg, "deg", "roll jitter amplitude").min(0).max(30);
  s.check(p + ".speed_max_m_s", ">= speed_min_m_s",
          [&o] { return o.speed_max_m_s >= o.speed_min_m_s; });
  s.check(p + ".height_max_m", ">= height_min_m",
          [&o] { return o.height_max_m >= o.height_min_m; });
}

namespace {

struct Flight {
  core::Vec2 xy;
  double yaw_rad, speed_m_s, height_m;
};

double clearance(const world::Forest& f, const core::Vec2& xy, double z, double radius) {
  return f.nearest({xy.x(), xy.y(), z}, radius).distance_m;
}

}  // namespace

std::vector<FramePairPoses> plan_training_flight(const world::Forest& forest,
                                                 const world::Rect& area, int count,
                                                 const TrainingFlightOptions& o, core::Rng& rng) {
  if (area.max_x - area.min_x < 4.0 || area.max_y - area.min_y < 4.0) {
    throw core::InputError("training flight: area must be at least 4 m x 4 m");
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double margin_y = std::min(3.0, 0.25 * (area.max_y - area.min_y));
  auto start = [&]() {
    Flight f;
    for (int tries = 0;; ++tries) {
      f.xy = {area.min_x + 1.0,
              area.min_y + margin_y + unit(rng) * (area.max_y - area.min_y - 2 * margin_y)};
      f.height_m = o.height_min_m + unit(rng) * (o.height_max_m - o.height_min_m);
      const double z = forest.ground().height(f.xy.x(), f.xy.y()) + f.height_m;
      if (clearance(forest, f.xy, z, o.avoid_radius_m) > o.avoid_radius_m || tries > 50) break;
    }
    f.yaw_rad = core::deg_to_rad(20.0) * (2 * unit(rng) - 1);
    f.speed_m_s = o.speed_min_m_s + unit(rng) * (o.speed_max_m_s - o.speed_min_m_s);
    return f;
  };

  constexpr double kStepM = 0.1;
  const double dt_s = 1.0 / o.camera_rate_hz;
  std::vector<FramePairPoses> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  Flight f = start();
  double since_save_m = 0, yaw_rate = 0;
  long steps = 0;
  const long max_steps = 1000L * std::max(count, 1) + 100000;
  // A pass ends at the far edge (tens of pairs) or, rarely, near a trunk; a forest that ends
  // every pass at once holds no flight and gives up early (each restart costs ~50 queries).
  long restarts = 0;
  const long max_restarts = 20L * std::max(count, 1) + 200;
  while (static_cast<int>(out.size()) < count && steps++ < max_steps && restarts <= max_restarts) {
    const double z = forest.ground().height(f.xy.x(), f.xy.y()) + f.height_m;
    // Steering: wander, return towards +x, keep inside the area, turn away from trunks.
    const double step_s = kStepM / f.speed_m_s;
    yaw_rate += -2.0 * yaw_rate * step_s +
                core::deg_to_rad(o.wander_rate_dps) * std::sqrt(2.0 * step_s) * normal(rng);
    core::Vec2 dir(std::cos(f.yaw_rad), std::sin(f.yaw_rad));
    dir += (std::abs(f.yaw_rad) > core::deg_to_rad(60.0) ? 0.5 : 0.1) * core::Vec2(1.0, 0.0);
    const double to_edge = std::min(f.xy.y() - area.min_y, area.max_y - f.xy.y());
    if (to_edge < margin_y) dir.y() += (f.xy.y() < 0.5 * (area.min_y + area.max_y) ? 0.2 : -0.2);
    const double d = clearance(forest, f.xy, z, o.avoid_radius_m);
    if (d < o.avoid_radius_m) {
      constexpr double kEps = 0.05;
      const core::Vec2 grad(
          clearance(forest, f.xy + core::Vec2(kEps, 0), z, o.avoid_radius_m + 1) -
              clearance(forest, f.xy - core::Vec2(kEps, 0), z, o.avoid_radius_m + 1),
          clearance(forest, f.xy + core::Vec2(0, kEps), z, o.avoid_radius_m + 1) -
              clearance(forest, f.xy - core::Vec2(0, kEps), z, o.avoid_radius_m + 1));
      if (grad.norm() > 1e-9) dir += 1.5 * (1.0 - d / o.avoid_radius_m) * grad.normalized();
    }
    constexpr double kMaxYaw = 80.0 * core::kPi / 180.0;  // flights head towards +x
    const double new_yaw =
        std::clamp(std::atan2(dir.y(), dir.x()) + yaw_rate * step_s, -kMaxYaw, kMaxYaw);
    const double turn_rate = std::remainder(new_yaw - f.yaw_rad, 2 * core::kPi) / step_s;
    f.yaw_rad = new_yaw;
    f.xy += kStepM * core::Vec2(std::cos(f.yaw_rad), std::sin(f.yaw_rad));
    since_save_m += kStepM;

    if (f.xy.x() > area.max_x - 1.0 || !area.contains(f.xy) || d < 0.5 * o.clearance_m) {
      f = start();  // the end of the area, or too near a trunk: a new pass
      ++restarts;
      continue;
    }
    if (since_save_m < o.frame_spacing_m) continue;
    const double z_now = forest.ground().height(f.xy.x(), f.xy.y()) + f.height_m;
    const core::Vec2 xy_prev =
        f.xy - f.speed_m_s * dt_s * core::Vec2(std::cos(f.yaw_rad), std::sin(f.yaw_rad));
    const double z_prev = forest.ground().height(xy_prev.x(), xy_prev.y()) + f.height_m;
    // Searched as far as the clearance itself: beyond the avoid radius "no tree found" is
    // no proof of clearance.
    const double reach_m = std::max(o.avoid_radius_m, o.clearance_m);
    if (clearance(forest, f.xy, z_now, reach_m) < o.clearance_m ||
        clearance(forest, xy_prev, z_prev, reach_m) < o.clearance_m) {
      continue;
    }
    since_save_m = 0;
    const double pitch =
        core::deg_to_rad(o.max_pitch_deg) * f.speed_m_s / o.speed_max_m_s * (0.7 + 0.3 * unit(rng));
    const double roll = core::deg_to_rad(o.max_roll_deg) * (2 * unit(rng) - 1);
    const double roll_prev = roll - core::deg_to_rad(1.0) * normal(rng);
    FramePairPoses pair;
    pair.speed_m_s = f.speed_m_s;
    pair.T_world_body =
        core::pose_from_xyz_ypr({f.xy.x(), f.xy.y(), z_now}, f.yaw_rad, pitch, roll);
    pair.T_world_body_prev = core::pose_from_xyz_ypr(
        {xy_prev.x(), xy_prev.y(), z_prev}, f.yaw_rad - turn_rate * dt_s, pitch, roll_prev);
    out.push_back(pair);
  }
  if (static_cast<int>(out.size()) < count) {
    throw core::InputError("training flight: found only " + std::to_string(out.size()) + " of " +
                           std::to_string(count) + " poses at least clearance_m " +
                           std::to_string(o.clearance_m) + " m from every tree in " +
                           std::to_string(steps) + " steps and " + std::to_string(restarts) +
                           " restarts; the forest is too dense for that clearance (lower "
                           "clearance_m or the tree density)");
  }
  return out;
}

}  // namespace thicket::sim
