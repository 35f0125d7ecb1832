// Pure pursuit on a simulated point mass that takes velocity set-points in its yaw-aligned
// frame: convergence onto a line, the analytic steady offset on an arc, and the blocked and
// no-path behaviours.
#include "thicket/control/pure_pursuit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/errors.h"

namespace thicket::control {
namespace {

// Kinematic vehicle: velocity follows the set-point with a first-order lag tau (0: at once).
struct PointMass {
  core::Vec3 p = core::Vec3::Zero();
  core::Vec3 v = core::Vec3::Zero();
  double yaw = 0;
  double tau_s = 0;

  core::Pose pose() const { return core::pose_from_xyz_ypr(p, yaw, 0, 0); }
  void step(const core::MotionCommand& cmd, double dt) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const core::Vec3 v_set(c * cmd.setpoint.x() - s * cmd.setpoint.y(),
                           s * cmd.setpoint.x() + c * cmd.setpoint.y(), cmd.setpoint.z());
    v = tau_s > 0 ? v + (v_set - v) * (dt / tau_s) : v_set;
    p += v * dt;
    yaw += cmd.yaw_rate_rad_s * dt;
  }
};

std::vector<core::Vec3> straight_path(double length) {
  std::vector<core::Vec3> path;
  for (int i = 0; i <= static_cast<int>(length * 10); ++i) path.emplace_back(0.1 * i, 0, 1.5);
  return path;
}

// Left-turning arc of radius R about (0, R), from the origin heading +x, through `angle`.
std::vector<core::Vec3> arc_path(double R, double angle) {
  std::vector<core::Vec3> path;
  const int n = static_cast<int>(R * angle / 0.05);
  for (int i = 0; i <= n; ++i) {
    const double a = angle * i / n;
    path.emplace_back(R * std::sin(a), R - R * std::cos(a), 1.5);
  }
  return path;
}

TEST(PurePursuit, ConvergesOnALine) {
  PurePursuit pp;
  pp.set_path(straight_path(40));
  PointMass m;
  m.p = {0, 1.0, 1.0};  // 1 m to the side and 0.5 m low
  m.yaw = 0.5;
  m.tau_s = 0.1;
  const double dt = 0.02;
  for (int k = 0; k < 500; ++k) m.step(pp.command(m.pose(), k * dt), dt);  // 10 s
  EXPECT_LT(std::abs(m.p.y()), 0.01);
  EXPECT_LT(std::abs(m.p.z() - 1.5), 0.01);
  EXPECT_LT(std::abs(m.yaw), 0.01);
  EXPECT_NEAR(m.v.norm(), pp.options().max_speed_m_s, 0.01);  // cruising at the bound
  EXPECT_NEAR(m.p.x(), 19.5, 1.0);
  EXPECT_LT(pp.tracking().cross_track_m, 0.01);
}

TEST(PurePursuit, SteadyOffsetOnAnArcIsTheLookaheadChord) {
  // With a lag-free vehicle and no D term, the vehicle settles on the circle of radius
  // R cos(L / R), where its velocity toward the waypoint (L of arc ahead) is tangent: an
  // inside offset of R (1 - cos(L / R)) = 0.0997 m for R = 5, L = 1.
  PurePursuitOptions o;
  o.kd_s = 0;
  PurePursuit pp(o);
  const double R = 5, L = o.lookahead_m;
  pp.set_path(arc_path(R, 1.5 * core::kPi));
  PointMass m;
  m.p = {0, -0.5, 1.5};  // outside the arc
  const double dt = 0.01;
  double worst_late = 0;
  for (int k = 0; k < 1000; ++k) {  // 10 s of the 23.6 m arc at 2 m/s
    m.step(pp.command(m.pose(), k * dt), dt);
    if (k >= 500) {
      const double radius = (m.p.head<2>() - core::Vec2(0, R)).norm();
      worst_late = std::max(worst_late, std::abs((R - radius) - R * (1 - std::cos(L / R))));
    }
  }
  EXPECT_LT(worst_late, 0.005);
  EXPECT_NEAR(pp.tracking().cross_track_m, R * (1 - std::cos(L / R)), 0.005);
}

TEST(PurePursuit, TracksAnArcWithDefaultsAndLag) {
  PurePursuit pp;
  pp.set_path(arc_path(4, core::kPi));
  PointMass m;
  m.p = {0, 0.4, 1.5};
  m.tau_s = 0.1;
  const double dt = 0.02;
  double worst = 0;
  for (int k = 0; k < 350; ++k) {
    m.step(pp.command(m.pose(), k * dt), dt);
    if (k >= 100 && !pp.tracking().at_end) worst = std::max(worst, pp.tracking().cross_track_m);
  }
  EXPECT_LT(worst, 0.2);
  // At the end of the path the waypoint stops there and the vehicle comes to rest on it.
  for (int k = 350; k < 700; ++k) m.step(pp.command(m.pose(), k * dt), dt);
  EXPECT_TRUE(pp.tracking().at_end);
  EXPECT_LT((m.p - core::Vec3(0, 8, 1.5)).norm(), 0.05);
  EXPECT_LT(m.v.norm(), 0.05);
}

TEST(PurePursuit, BlockedHoversOrTurnsInPlace) {
  PurePursuitOptions ho;
  ho.on_blocked = OnBlocked::kHover;
  PurePursuit hover(ho);
  hover.set_path(straight_path(5));
  hover.set_blocked();
  core::MotionCommand c = hover.command(core::Pose::Identity(), 0.0);
  EXPECT_EQ(c.mode, core::MotionCommand::Mode::kVelocity);
  EXPECT_EQ(c.setpoint, core::Vec3::Zero());
  EXPECT_EQ(c.yaw_rate_rad_s, 0.0);
  hover.set_path(straight_path(5));  // the next plan clears it
  EXPECT_FALSE(hover.blocked());
  EXPECT_GT(hover.command(core::Pose::Identity(), 0.1).setpoint.x(), 1.0);

  PurePursuitOptions o;
  o.on_blocked = OnBlocked::kTurnInPlace;
  o.turn_in_place_rate_rad_s = 0.6;
  PurePursuit turn(o);
  turn.set_blocked(-1);
  c = turn.command(core::Pose::Identity(), 0.0);
  EXPECT_EQ(c.setpoint, core::Vec3::Zero());
  EXPECT_EQ(c.yaw_rate_rad_s, -0.6);
  turn.set_blocked(1);
  EXPECT_EQ(turn.command(core::Pose::Identity(), 0.0).yaw_rate_rad_s, 0.6);
}

TEST(PurePursuit, NoPathHovers) {
  PurePursuit pp;
  EXPECT_FALSE(pp.has_path());
  EXPECT_EQ(pp.command(core::Pose::Identity(), 0.0).setpoint, core::Vec3::Zero());
  pp.set_path({core::Vec3(1, 0, 0)});  // one point is no path
  EXPECT_FALSE(pp.has_path());
  EXPECT_EQ(pp.command(core::Pose::Identity(), 0.0).setpoint, core::Vec3::Zero());
}

TEST(PurePursuit, SetPointIsInTheYawAlignedFrame) {
  // Facing +y with the path along +x: the waypoint is to the body's right (-y) and the yaw rate
  // turns right.
  PurePursuit pp;
  pp.set_path(straight_path(10));
  const core::MotionCommand c =
      pp.command(core::pose_from_xyz_ypr({0, 0, 1.5}, core::kPi / 2, 0, 0), 0.0);
  EXPECT_NEAR(c.setpoint.x(), 0, 1e-9);
  EXPECT_NEAR(c.setpoint.y(), -2.0, 1e-9);
  EXPECT_LT(c.yaw_rate_rad_s, 0);
  EXPECT_NEAR(pp.tracking().waypoint.x(), 1.0, 1e-9);
}

TEST(PurePursuit, DefaultsAreValidAndDirectlyBuiltOptionsMeetTheConfigRules) {
  EXPECT_NO_THROW(PurePursuit{});
  PurePursuitOptions o;
  o.lookahead_m = 0;
  try {
    PurePursuit p(o);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "control.pursuit.lookahead_m = 0: must be > 0");
  }
  o = {};
  o.on_blocked = static_cast<OnBlocked>(3);
  EXPECT_THROW(PurePursuit{o}, core::ConfigError);
}

}  // namespace
}  // namespace thicket::control
