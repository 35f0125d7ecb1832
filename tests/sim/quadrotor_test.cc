#include "thicket/sim/quadrotor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/sim/attitude.h"

namespace thicket::sim {
namespace {

using core::MotionCommand;
using core::Vec3;

constexpr double kDt = 0.01;

MotionCommand velocity(const Vec3& v, double yaw_rate = 0) {
  MotionCommand c;
  c.setpoint = v;
  c.yaw_rate_rad_s = yaw_rate;
  return c;
}

MotionCommand acceleration(const Vec3& a) {
  MotionCommand c;
  c.mode = MotionCommand::Mode::kAcceleration;
  c.setpoint = a;
  return c;
}

TEST(Attitude, ThrustAxisAndHeadingGiveTheYawPitchRotation) {
  // Level: pure yaw. Axis tilted forward by theta at heading psi: yaw psi, pitch theta (nose down).
  const double psi = 0.8, theta = core::deg_to_rad(25);
  EXPECT_TRUE(rotation_from_z_and_heading(Vec3::UnitZ(), psi)
                  .isApprox(core::rotation_from_ypr(psi, 0, 0), 1e-12));
  const Vec3 z(std::sin(theta) * std::cos(psi), std::sin(theta) * std::sin(psi), std::cos(theta));
  EXPECT_TRUE(rotation_from_z_and_heading(3 * z, psi)
                  .isApprox(core::rotation_from_ypr(psi, theta, 0), 1e-12));
  EXPECT_NEAR(tilt_rad(core::rotation_from_ypr(psi, theta, 0)), theta, 1e-12);
  const Vec3 w(0.3, -0.2, 0.5);
  EXPECT_TRUE(rotation_log(Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix())
                  .isApprox(w, 1e-12));
  EXPECT_NEAR(wrap_angle(3 * core::kPi + 0.1), -core::kPi + 0.1, 1e-12);
}

TEST(Quadrotor, HoverHoldsAltitudeAndPositionWhileYawing) {
  Quadrotor quad(QuadrotorOptions{}, core::pose_from_xyz_ypr(Vec3(1, 2, 2), 0.3, 0, 0));
  core::Rng rng(1);
  double max_dz = 0, max_dxy = 0;
  for (int i = 0; i < 1000; ++i) {
    quad.step(velocity(Vec3::Zero(), i < 500 ? 0.5 : 0.0), kDt, rng);
    const Vec3 p = quad.state().T_world_body.translation();
    max_dz = std::max(max_dz, std::abs(p.z() - 2));
    max_dxy = std::max(max_dxy, (p.head<2>() - core::Vec2(1, 2)).norm());
  }
  EXPECT_NEAR(quad.state().t_s, 10.0, 1e-9);
  EXPECT_LT(max_dz, 0.01);
  EXPECT_LT(max_dxy, 0.01);
  EXPECT_NEAR(quad.thrust_n(), 1.5 * 9.81, 1e-6);
  EXPECT_NEAR(quad.heading_rad(), wrap_angle(0.3 + 0.5 * 5.0), 0.01);
}

TEST(Quadrotor, VelocityStepConvergesToSetPointInTheYawAlignedFrame) {
  Quadrotor quad(QuadrotorOptions{}, core::pose_from_xyz_ypr(Vec3(0, 0, 2), core::kPi / 2, 0, 0));
  core::Rng rng(1);
  for (int i = 0; i < 500; ++i) quad.step(velocity(Vec3(1, -1, 0.5)), kDt, rng);
  // Heading 90 deg: body forward is world +y, body left is world -x.
  EXPECT_NEAR((quad.state().v_world_m_s - Vec3(1, 1, 0.5)).norm(), 0, 0.01)
      << quad.state().v_world_m_s.transpose();
  // At constant velocity the thrust tilts only to cancel the drag (c v / g).
  EXPECT_NEAR(tilt_rad(quad.state().T_world_body.linear()),
              std::atan2(0.3 * std::sqrt(2.0), 9.81 + 0.3 * 0.5), 0.002);
}

TEST(Quadrotor, VelocityResponseIsFirstOrderWithTheLoopGain) {
  QuadrotorOptions o;
  o.attitude_tau_s = 0.02;  // nearly instant attitude: v(t) ~ v_set (1 - exp(-k t))
  Quadrotor quad(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  core::Rng rng(1);
  for (int i = 0; i < 50; ++i) quad.step(velocity(Vec3(1, 0, 0)), kDt, rng);
  EXPECT_NEAR(quad.state().v_world_m_s.x(), 1 - std::exp(-2.0 * 0.5), 0.03);
}

TEST(Quadrotor, PitchesNoseDownWhileAcceleratingForward) {
  Quadrotor quad(QuadrotorOptions{}, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  core::Rng rng(1);
  double min_nose_z = 1, max_nose_z = -1;
  for (int i = 0; i < 100; ++i) {
    quad.step(velocity(Vec3(3, 0, 0)), kDt, rng);
    const core::Mat3 R = quad.state().T_world_body.linear();
    if (i >= 5) {
      min_nose_z = std::min(min_nose_z, R(2, 0));
      EXPECT_LT(R(2, 0), 0) << "step " << i;  // body x points below the horizon
    }
    EXPECT_GT(quad.state().a_world_m_s2.x(), 0) << "step " << i;
  }
  EXPECT_LT(min_nose_z, -std::sin(core::deg_to_rad(20)));  // a clear tilt, not noise
  // Braking pitches the nose up.
  for (int i = 0; i < 50; ++i) {
    quad.step(velocity(Vec3::Zero()), kDt, rng);
    if (i >= 10) max_nose_z = std::max(max_nose_z, quad.state().T_world_body.linear()(2, 0));
  }
  EXPECT_GT(max_nose_z, std::sin(core::deg_to_rad(10)));
}

TEST(Quadrotor, TiltNeverExceedsTheLimit) {
  QuadrotorOptions o;
  o.gust_sigma_m_s = 3.0;
  o.gust_correlation_s = 0.5;
  Quadrotor quad(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  core::Rng rng(5);
  const double limit = core::deg_to_rad(o.max_tilt_deg);
  double max_tilt = 0;
  for (int i = 0; i < 1200; ++i) {
    const int phase = (i / 100) % 4;
    const Vec3 v = phase == 0   ? Vec3(5, 0, 0)
                   : phase == 1 ? Vec3(0, -5, 0)
                   : phase == 2 ? Vec3(-5, 5, 0)
                                : Vec3(0, 0, 0);
    quad.step(i < 800 ? velocity(v, 1.0) : acceleration(Vec3(-40, 30, 0)), kDt, rng);
    const double t = tilt_rad(quad.state().T_world_body.linear());
    ASSERT_LE(t, limit + 1e-9) << "step " << i;
    max_tilt = std::max(max_tilt, t);
  }
  EXPECT_GT(max_tilt, 0.95 * limit);  // the limit was reached
}

TEST(Quadrotor, SpeedIsLimitedInBothModes) {
  const QuadrotorOptions o;
  core::Rng rng(1);
  Quadrotor by_velocity(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  Quadrotor by_acceleration(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  for (int i = 0; i < 800; ++i) {
    by_velocity.step(velocity(Vec3(8, 6, 0)), kDt, rng);
    by_acceleration.step(acceleration(Vec3(0, 4, 0)), kDt, rng);
  }
  EXPECT_NEAR((by_velocity.state().v_world_m_s - Vec3(4, 3, 0)).norm(), 0, 0.01);
  EXPECT_NEAR(by_acceleration.state().v_world_m_s.norm(), o.max_speed_m_s, 0.05);
  EXPECT_NEAR(by_acceleration.state().v_world_m_s.y(), o.max_speed_m_s, 0.05);
}

TEST(Quadrotor, ThrustAndYawRateAreLimited) {
  QuadrotorOptions o;
  Quadrotor quad(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  core::Rng rng(1);
  MotionCommand up = acceleration(Vec3(0, 0, 100));
  up.yaw_rate_rad_s = 10;
  for (int i = 0; i < 100; ++i) {
    quad.step(up, kDt, rng);
    ASSERT_LE(quad.thrust_n(), o.max_thrust_to_weight * o.mass_kg * o.gravity_m_s2 + 1e-9);
    ASSERT_LE(quad.state().a_world_m_s2.z(), (o.max_thrust_to_weight - 1) * o.gravity_m_s2 + 1e-9);
  }
  // The heading lags a ramp by tau, so its rate reaches the limit as 1 - exp(-t / tau).
  EXPECT_NEAR(quad.state().omega_body_rad_s.z(), o.max_yaw_rate_rad_s, 1e-3);
  EXPECT_NEAR(quad.state().omega_body_rad_s.head<2>().norm(), 0, 1e-9);
}

std::vector<Vec3> gusty_flight(std::uint64_t seed) {
  QuadrotorOptions o;
  o.gust_sigma_m_s = 1.0;
  Quadrotor quad(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
  core::Rng rng(seed);
  std::vector<Vec3> out;
  for (int i = 0; i < 300; ++i) {
    quad.step(velocity(Vec3(1, 0, 0)), kDt, rng);
    out.push_back(quad.state().T_world_body.translation());
  }
  return out;
}

TEST(Quadrotor, SameSeedSameGustyTrajectoryDifferentSeedsDiffer) {
  const auto a = gusty_flight(11), b = gusty_flight(11), c = gusty_flight(12);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  EXPECT_GT((a.back() - c.back()).norm(), 1e-3);
  // Gusts push the vehicle off the calm path (which stays at y = 0, z = 2).
  EXPECT_GT(std::hypot(a.back().y(), a.back().z() - 2), 1e-3);
}

TEST(Quadrotor, WindIsOrnsteinUhlenbeckWithItsSigmaAndCorrelationTime) {
  QuadrotorOptions o;
  o.gust_sigma_m_s = 2.0;
  o.gust_correlation_s = 0.2;
  o.integration_step_s = 0.01;
  const int runs = 400;
  double var = 0, cov = 0;
  for (int r = 0; r < runs; ++r) {
    Quadrotor quad(o, core::pose_from_xyz_ypr(Vec3(0, 0, 2), 0, 0, 0));
    core::Rng rng(100 + r);
    for (int i = 0; i < 100; ++i) quad.step(velocity(Vec3::Zero()), kDt, rng);  // 5 tau burn-in
    const Vec3 w0 = quad.wind_world_m_s();
    for (int i = 0; i < 20; ++i) quad.step(velocity(Vec3::Zero()), kDt, rng);  // lag 1 tau
    var += w0.squaredNorm();
    cov += w0.dot(quad.wind_world_m_s());
  }
  var /= 3.0 * runs;
  cov /= 3.0 * runs;
  EXPECT_NEAR(std::sqrt(var) / 2.0, 1.0, 0.06);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.08);
}

TEST(Quadrotor, DescribeChecksThrustAgainstTilt) {
  QuadrotorOptions o;
  core::ConfigSchema s;
  describe(s, "sim.quadrotor", o);
  EXPECT_EQ(s.entries().size(), 16u);
  EXPECT_NO_THROW(s.validate());
  o.max_thrust_to_weight = 1.1;  // below 1 / cos(30 deg) = 1.155
  EXPECT_THROW(s.validate(), core::ConfigError);
  o.max_thrust_to_weight = 2;
  o.integration_step_s = 0.05;
  EXPECT_THROW(s.validate(), core::ConfigError);
}

}  // namespace
}  // namespace thicket::sim

namespace thicket::sim {
namespace {

// Dryden gusts: each component's std dev is its sigma, the longitudinal one decorrelates over
// L_u / V, and the mean wind is added; the same seed gives the same air.
TEST(Wind, DrydenGustsHaveTheirSigmaAndScaleAndTheMeanIsAdded) {
  WindOptions o;
  o.model = "dryden";
  o.sigma_m_s = 1.0;
  o.length_m = 20.0;
  o.vertical_length_m = 3.0;
  o.mean_m_s = {1.0, -0.5, 0.0};
  Wind wind(o);
  core::Rng rng(5);
  const double dt = 0.01, v = 2.0;                       // L_u / V = 10 s
  for (int k = 0; k < 2000; ++k) wind.step(dt, v, rng);  // past the start
  const int n = 400000, lag = 1000;                      // 4000 s; lag 10 s
  std::vector<core::Vec3> g(n);
  for (int k = 0; k < n; ++k) {
    wind.step(dt, v, rng);
    g[k] = wind.gust_world_m_s();
  }
  core::Vec3 var = core::Vec3::Zero();
  double cov_lag = 0;
  for (int k = 0; k < n; ++k) {
    var += g[k].cwiseProduct(g[k]);
    if (k + lag < n) cov_lag += g[k].x() * g[k + lag].x();
  }
  var /= n;
  cov_lag /= n - lag;
  EXPECT_NEAR(std::sqrt(var.x()), 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(var.y()), 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(var.z()), 0.51, 0.05);
  EXPECT_NEAR(cov_lag / var.x(), std::exp(-1.0), 0.12);  // e^-1 at L_u / V
  EXPECT_NEAR((wind.velocity_world_m_s() - wind.gust_world_m_s() - o.mean_m_s).norm(), 0.0, 1e-12);
  Wind a(o), b(o);
  core::Rng ra(9), rb(9);
  for (int k = 0; k < 100; ++k) a.step(dt, v, ra), b.step(dt, v, rb);
  EXPECT_EQ(a.gust_world_m_s(), b.gust_world_m_s());
  o.sigma_m_s = 0;  // calm: nothing drawn, the mean alone
  Wind calm(o);
  core::Rng rc(9);
  const auto before = rc;
  calm.step(dt, v, rc);
  EXPECT_EQ(rc, before);
  EXPECT_EQ(calm.velocity_world_m_s(), o.mean_m_s);
}

// The airspeed the filters see includes the gusts: at rest or slow in the air, that feedback
// once made the Dryden gusts grow without bound (an overflow in flight, after minutes).
TEST(Wind, DrydenGustsStayBoundedWhenTheirOwnAirspeedFeedsThem) {
  WindOptions o;
  o.model = "dryden";
  o.sigma_m_s = 0.5;
  for (const double vehicle_m_s : {0.0, 0.3, 1.0, 2.0}) {
    Wind wind(o);
    core::Rng rng(1);
    double largest = 0, sum2 = 0;
    const int n = 1000000;  // 2000 s at 2 ms
    for (int k = 0; k < n; ++k) {
      const double airspeed = (core::Vec3(vehicle_m_s, 0, 0) - wind.velocity_world_m_s()).norm();
      wind.step(0.002, airspeed, rng);
      largest = std::max(largest, wind.gust_world_m_s().cwiseAbs().maxCoeff());
      sum2 += wind.gust_world_m_s().y() * wind.gust_world_m_s().y();
    }
    EXPECT_LT(largest, 8 * o.sigma_m_s) << "vehicle at " << vehicle_m_s << " m/s";
    EXPECT_NEAR(std::sqrt(sum2 / n), o.sigma_m_s, 0.25 * o.sigma_m_s) << vehicle_m_s;
  }
}

TEST(Wind, AQuadrotorInAMeanWindHoldsItsSetPoint) {
  QuadrotorOptions o;
  o.mean_wind_m_s = {0.0, 2.0, 0.0};
  o.gust_model = "dryden";
  o.gust_sigma_m_s = 0.3;
  Quadrotor q(o, core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0));
  core::Rng rng(3);
  core::MotionCommand hover;
  hover.mode = core::MotionCommand::Mode::kVelocity;
  for (int k = 0; k < 500; ++k) q.step(hover, 0.02, rng);  // 10 s
  // The velocity loop holds against the wind: the drift is the loop's, not the wind's 2 m/s.
  EXPECT_LT(std::abs(q.state().v_world_m_s.y()), 0.6);
  EXPECT_GT(q.wind_world_m_s().y(), 1.0);
}

}  // namespace
}  // namespace thicket::sim
