// Known motions of the downward camera for evaluating odometry: flown paths (a figure-8 and
// a line at constant height and speed, with the attitude a quadrotor needs for the path's
// acceleration, i.e. the thrust axis along a + g e_z as in Mellinger and Kumar, ICRA 2011,
// and a small attitude wobble of the autopilot), and a walk with the vehicle carried by hand
// around an oval, with the step's bob, sway and hand tilt (the paper's evaluation: "We held
// the quadrotor in our hand and walked over artificial camouflage texture").
// Speeds are constant along the path: the curve parameter follows dtheta/dt = v / |c'(theta)|
// (integrated once with RK4, interpolated by cubic Hermite). Body rates come from central
// differences of the attitude.
#pragma once

#include <string>
#include <vector>

#include "thicket/sim/vehicle_state.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct EvalPathOptions {
  double height_m = 1.5;               // flown paths: body height above the ground
  double figure8_yaw_rate_deg_s = 17;  // figure-8: sized so that the heading turns at most this
  double wobble_deg = 1.0;             // flown paths: roll wobble amplitude (pitch: 0.8 of it)
  double wobble_hz = 1.5;              // flown paths: roll wobble frequency (pitch: 0.73 of it)
  double walk_height_m = 1.0;          // walk: mean body height of the carried vehicle
  double walk_length_m = 8.0;          // walk: length of the oval (ellipse major axis)
  double walk_width_m = 5.0;           // walk: width of the oval (ellipse minor axis)
  double step_hz = 1.8;                // walk: steps per second (bob; sway at half of it)
  double sway_m = 0.04;                // walk: sideways sway amplitude
  double bob_m = 0.02;                 // walk: vertical bob amplitude
  double hand_tilt_deg = 3.0;          // walk: roll (and 0.7 of it pitch) of the hand
};

void describe(core::ConfigSchema& schema, const std::string& prefix, EvalPathOptions& opts);

enum class EvalPathKind { kFigure8, kWalk, kLine };
// "figure8", "walk" or "line"; throws core::InputError naming the choices otherwise.
EvalPathKind parse_eval_path_kind(const std::string& name);

class EvalPath {
 public:
  // Throws core::InputError for a speed that is not positive.
  EvalPath(EvalPathKind kind, double speed_m_s, const EvalPathOptions& opts = {});

  // The true state at t_s >= 0 (position starts near the origin).
  VehicleState state(double t_s) const;
  // The largest body rate over [0, seconds], sampled every 10 ms.
  double max_rate_rad_s(double seconds) const;
  double speed_m_s() const { return speed_m_s_; }
  EvalPathKind kind() const { return kind_; }

 private:
  struct Curve {  // the planar curve and its first two derivatives at theta
    core::Vec2 c, d1, d2;
  };
  Curve curve(double theta) const;
  double theta(double t_s, double* theta_dot) const;
  core::Vec3 position(double t_s) const;
  core::Mat3 attitude(double t_s) const;

  const EvalPathKind kind_;
  const double speed_m_s_;
  const EvalPathOptions opts_;
  double scale_m_ = 1;  // figure-8 half width
  double period_s_ = 0;
  double node_dt_s_ = 1e-3;
  std::vector<double> theta_nodes_, theta_dot_nodes_;
};

}  // namespace thicket::sim
