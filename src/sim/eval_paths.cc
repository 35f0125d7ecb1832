#include "thicket/sim/eval_paths.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/sim/attitude.h"

namespace thicket::sim {

using core::Mat3;
using core::Vec2;
using core::Vec3;

void describe(core::ConfigSchema& s, const std::string& p, EvalPathOptions& o) {
  s.add(p + ".height_m", &o.height_m, "m", "flown paths: body height above the ground")
      .min(0, true);
  s.add(p + ".figure8_yaw_rate_deg_s", &o.figure8_yaw_rate_deg_s, "deg/s",
        "figure-8: sized so that the heading turns at most this fast")
      .min(0, true)
      .max(360);
  s.add(p + ".wobble_deg", &o.wobble_deg, "deg",
        "flown paths: roll wobble amplitude of the autopilot (pitch 0.8 of it)")
      .min(0)
      .max(30);
  s.add(p + ".wobble_hz", &o.wobble_hz, "Hz",
        "flown paths: roll wobble frequency (pitch 0.73 of it)")
      .min(0);
  s.add(p + ".walk_height_m", &o.walk_height_m, "m", "walk: mean height of the carried vehicle")
      .min(0, true);
  s.add(p + ".walk_length_m", &o.walk_length_m, "m", "walk: length of the oval (major axis)")
      .min(0, true);
  s.add(p + ".walk_width_m", &o.walk_width_m, "m", "walk: width of the oval (minor axis)")
      .min(0, true);
  s.add(p + ".step_hz", &o.step_hz, "Hz", "walk: steps per second (bob; sway at half of it)")
      .min(0);
  s.add(p + ".sway_m", &o.sway_m, "m", "walk: sideways sway amplitude").min(0);
  s.add(p + ".bob_m", &o.bob_m, "m", "walk: vertical bob amplitude").min(0);
  s.add(p + ".hand_tilt_deg", &o.hand_tilt_deg, "deg",
        "walk: roll sway of the hand (pitch 0.7 of it)")
      .min(0)
      .max(30);
}

EvalPathKind parse_eval_path_kind(const std::string& name) {
  if (name == "figure8") return EvalPathKind::kFigure8;
  if (name == "walk") return EvalPathKind::kWalk;
  if (name == "line") return EvalPathKind::kLine;
  throw core::InputError("--path " + name + ": expected figure8, walk or line");
}

EvalPath::EvalPath(EvalPathKind kind, double speed_m_s, const EvalPathOptions& opts)
    : kind_(kind), speed_m_s_(speed_m_s), opts_(opts) {
  if (!(speed_m_s > 0) || !std::isfinite(speed_m_s)) {
    throw core::InputError("--speed " + std::to_string(speed_m_s) + ": must be positive (m/s)");
  }
  if (kind_ == EvalPathKind::kLine) return;
  if (kind_ == EvalPathKind::kFigure8) {
    // Lemniscate of Gerono x = A sin(theta), y = A sin(theta) cos(theta): the heading turns at
    // v * curvature, and the curvature is k1(theta) / A with k1 that of A = 1 (largest beside
    // the tips, found by sampling).
    double k1_max = 0;
    for (int i = 0; i < 20000; ++i) {
      const double th = 2 * core::kPi * i / 20000.0;
      const Vec2 d1(std::cos(th), std::cos(2 * th)), d2(-std::sin(th), -2 * std::sin(2 * th));
      k1_max =
          std::max(k1_max, std::abs(d1.x() * d2.y() - d1.y() * d2.x()) / std::pow(d1.norm(), 3));
    }
    scale_m_ = speed_m_s_ * k1_max / core::deg_to_rad(opts_.figure8_yaw_rate_deg_s);
  }
  // theta(t) with dtheta/dt = v / |c'(theta)| over one loop and a little more, by RK4.
  auto rate = [&](double th) { return speed_m_s_ / curve(th).d1.norm(); };
  double th = 0, t = 0;
  theta_nodes_.push_back(0);
  theta_dot_nodes_.push_back(rate(0));
  const double h = node_dt_s_;
  while (th < 2 * core::kPi + 0.1) {
    const double k1 = rate(th), k2 = rate(th + 0.5 * h * k1), k3 = rate(th + 0.5 * h * k2),
                 k4 = rate(th + h * k3);
    const double next = th + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (th < 2 * core::kPi && next >= 2 * core::kPi) {
      period_s_ = t + h * (2 * core::kPi - th) / (next - th);
    }
    th = next;
    t += h;
    theta_nodes_.push_back(th);
    theta_dot_nodes_.push_back(rate(th));
  }
}

EvalPath::Curve EvalPath::curve(double th) const {
  const double s = std::sin(th), c = std::cos(th);
  if (kind_ == EvalPathKind::kFigure8) {
    const double A = scale_m_;
    return {A * Vec2(s, s * c), A * Vec2(c, std::cos(2 * th)), A * Vec2(-s, -2 * std::sin(2 * th))};
  }
  // Walk: an ellipse starting at its lower end, heading +x.
  const double a = 0.5 * opts_.walk_length_m, b = 0.5 * opts_.walk_width_m;
  return {Vec2(a * s, b * (1 - c)), Vec2(a * c, b * s), Vec2(-a * s, b * c)};
}

double EvalPath::theta(double t_s, double* theta_dot) const {
  const double loops = std::floor(t_s / period_s_);
  const double tl = t_s - loops * period_s_;
  const auto i = std::min(static_cast<std::size_t>(tl / node_dt_s_), theta_nodes_.size() - 2);
  const double h = node_dt_s_, u = (tl - static_cast<double>(i) * h) / h;
  const double p0 = theta_nodes_[i], p1 = theta_nodes_[i + 1];
  const double m0 = theta_dot_nodes_[i] * h, m1 = theta_dot_nodes_[i + 1] * h;
  const double u2 = u * u, u3 = u2 * u;
  const double value = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 +
                       (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
  if (theta_dot) {
    *theta_dot = ((6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (-6 * u2 + 6 * u) * p1 +
                  (3 * u2 - 2 * u) * m1) /
                 h;
  }
  return value + loops * 2 * core::kPi;
}

Vec3 EvalPath::position(double t) const {
  if (kind_ == EvalPathKind::kLine) return Vec3(speed_m_s_ * t, 0, opts_.height_m);
  const Curve k = curve(theta(t, nullptr));
  if (kind_ == EvalPathKind::kFigure8) return Vec3(k.c.x(), k.c.y(), opts_.height_m);
  const Vec2 tangent = k.d1.normalized(), normal(-tangent.y(), tangent.x());
  const double w = 2 * core::kPi * opts_.step_hz;
  const Vec2 xy = k.c + opts_.sway_m * std::sin(0.5 * w * t) * normal;
  return Vec3(xy.x(), xy.y(), opts_.walk_height_m + opts_.bob_m * std::sin(w * t));
}

Mat3 EvalPath::attitude(double t) const {
  if (kind_ == EvalPathKind::kWalk) {
    const Curve k = curve(theta(t, nullptr));
    const double heading = std::atan2(k.d1.y(), k.d1.x());
    const double w = 2 * core::kPi * opts_.step_hz;
    const double tilt = core::deg_to_rad(opts_.hand_tilt_deg);
    return core::rotation_from_ypr(heading, 0.7 * tilt * std::sin(w * t + 0.5),
                                   tilt * std::sin(0.5 * w * t + 1.0));
  }
  // Flown: thrust axis along the acceleration plus gravity, heading along the velocity.
  Vec3 a = Vec3::Zero();
  double heading = 0;
  if (kind_ == EvalPathKind::kFigure8) {
    double th_dot = 0;
    const double th = theta(t, &th_dot);
    const Curve k = curve(th);
    const double n = k.d1.norm();
    const double th_ddot = -speed_m_s_ * k.d1.dot(k.d2) / (n * n * n) * th_dot;
    const Vec2 a2 = k.d2 * th_dot * th_dot + k.d1 * th_ddot;
    a = Vec3(a2.x(), a2.y(), 0);
    heading = std::atan2(k.d1.y(), k.d1.x());
  }
  const double w = 2 * core::kPi * opts_.wobble_hz, amp = core::deg_to_rad(opts_.wobble_deg);
  const Mat3 wobble =
      core::rotation_from_ypr(0, 0.8 * amp * std::sin(0.73 * w * t + 0.3), amp * std::sin(w * t));
  return rotation_from_z_and_heading(a + Vec3(0, 0, 9.81), heading) * wobble;
}

VehicleState EvalPath::state(double t) const {
  VehicleState s;
  s.t_s = t;
  s.T_world_body.setIdentity();
  s.T_world_body.linear() = attitude(t);
  s.T_world_body.translation() = position(t);
  const double h = 1e-3, ha = 1e-4;
  const Vec3 p_m = position(t - h), p_0 = s.T_world_body.translation(), p_p = position(t + h);
  s.v_world_m_s = (p_p - p_m) / (2 * h);
  s.a_world_m_s2 = (p_p - 2 * p_0 + p_m) / (h * h);
  s.omega_body_rad_s = rotation_log(attitude(t - ha).transpose() * attitude(t + ha)) / (2 * ha);
  return s;
}

double EvalPath::max_rate_rad_s(double seconds) const {
  double m = 0;
  for (double t = 0; t <= seconds; t += 0.01) m = std::max(m, state(t).omega_body_rad_s.norm());
  return m;
}

}  // namespace thicket::sim
