// A vehicle's own program flying the installed flight stack (thicket::stack alone, no
// simulator): docs/library.md walks through it. The "vehicle" here is a stand-in: it follows
// the command exactly, knows its pose (as from motion capture) and has a forward range sensor
// (8 m, 120 degrees across) that returns points on the poles it sees. Usage:
// own_vehicle VEHICLE.yml. Exit 0 when it has flown 25 m toward the goal without its airframe
// touching a pole.
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "thicket/stack/vehicle_config.h"

namespace {

using thicket::core::Vec3;

struct Pole {
  double x_m, y_m, radius_m;
};

constexpr double kRangeM = 8.0;
constexpr double kHalfFovRad = thicket::core::deg_to_rad(60.0);
constexpr double kAirframeRadiusM = 0.3;  // the simulator's (sim.flight.airframe_radius_m)

// What the range sensor sees at T_world_body: points on the near side of every pole within
// its range and field of view, in the body frame.
thicket::core::PointSet sense(const std::vector<Pole>& poles,
                              const thicket::core::Pose& T_world_body, double t_s) {
  thicket::core::PointSet seen{t_s, {}};
  const thicket::core::Pose T_body_world = T_world_body.inverse();
  for (const Pole& p : poles) {
    const Vec3 centre(p.x_m, p.y_m, T_world_body.translation().z());
    const Vec3 c_body = T_body_world * centre;
    if (c_body.head<2>().norm() > kRangeM || c_body.x() <= 0 ||
        std::abs(std::atan2(c_body.y(), c_body.x())) > kHalfFovRad) {
      continue;
    }
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * thicket::core::kPi * k / 16;
      const Vec3 normal(std::cos(a), std::sin(a), 0);
      if (normal.dot(T_world_body.translation() - centre) <= 0) continue;  // the far side
      for (double dz = -1.0; dz <= 1.0; dz += 0.5) {
        seen.p_body.push_back(T_body_world * (centre + p.radius_m * normal + Vec3(0, 0, dz)));
      }
    }
  }
  return seen;
}

}  // namespace

int main(int argc, char** argv) try {
  using namespace thicket;
  if (argc != 2) {
    std::fprintf(stderr, "usage: own_vehicle VEHICLE.yml\n");
    return 2;
  }
  // The stack as the file configures it, for the sensors this vehicle has.
  const stack::VehicleConfig config = stack::load_vehicle_config(argv[1]);
  const auto flight = stack::make_flight_stack(config, stack::PerceptionMode::kPoints,
                                               stack::PoseSource::kExternal);

  const std::vector<Pole> poles{{6, 0.2, 0.3}, {11, -1.0, 0.3}, {15, 1.2, 0.3}, {20, 0.0, 0.4}};
  core::Pose T_world_body = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0);
  double yaw_rad = 0;
  flight->reset(T_world_body);
  flight->set_goal({Vec3::Zero(), Vec3::UnitX()});

  const double dt_s = 0.02;  // the control loop at 50 Hz, the range sensor at 5 Hz
  for (long k = 0; k < 3000 && T_world_body.translation().x() < 25; ++k) {
    const double t_s = k * dt_s;
    flight->add_pose({t_s, T_world_body});
    if (k % 10 == 0) flight->add_points(sense(poles, T_world_body, t_s));
    const stack::StackOutput out = flight->step(t_s);
    // The stand-in follows the velocity set-point (yaw-aligned body frame) and the yaw rate.
    const Vec3 v_world = core::rotation_from_ypr(yaw_rad, 0, 0) * out.command.setpoint;
    const Vec3 p = T_world_body.translation() + v_world * dt_s;
    yaw_rad += out.command.yaw_rate_rad_s * dt_s;
    T_world_body = core::pose_from_xyz_ypr(p, yaw_rad, 0, 0);
    for (const Pole& pole : poles) {
      if (std::hypot(p.x() - pole.x_m, p.y() - pole.y_m) < pole.radius_m + kAirframeRadiusM) {
        std::printf("touched the pole at (%.1f, %.1f) at t = %.2f s\n", pole.x_m, pole.y_m, t_s);
        return 1;
      }
    }
    if (k % 250 == 0) {
      std::printf("t %5.1f s  x %5.1f m  y %5.2f m  plan %s\n", t_s, p.x(), p.y(),
                  planning::to_string(out.status.plan));
    }
  }
  const double x_m = T_world_body.translation().x();
  std::printf("flew %.1f m toward the goal past %zu poles\n", x_m, poles.size());
  return x_m >= 25 ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "own_vehicle: %s\n", e.what());
  return 2;
}
