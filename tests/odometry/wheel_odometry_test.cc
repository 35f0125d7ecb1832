// Wheel odometry on known wheel paths: the counts are those quadrature encoders give for the
// exact wheel angles of a straight run and of arcs (floor of turns times 1633).
#include "thicket/odometry/wheel_odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/errors.h"

namespace thicket::odometry {
namespace {

constexpr double kRadius = 0.1, kTrack = 0.5;
constexpr int kCpr = 1633;

// A skid-steer wheel path: per second, the left and right surface distances (one leg).
struct Leg {
  double seconds, left_m_s, right_m_s;
};

// Feeds readings at 50 Hz; the wheels of a side turn alike, `chi` and `slip` make the body
// move as the Mandow model says while the wheels turn as commanded.
WheelUpdate drive(WheelOdometry& odo, const std::vector<Leg>& legs) {
  double angle_l = 0, angle_r = 0, t = 0;
  auto reading = [&] {
    core::EncoderReading r;
    r.t_s = t;
    const auto counts = [](double angle) {
      return static_cast<std::int64_t>(std::floor(angle / (2 * core::kPi) * kCpr));
    };
    r.counts = {counts(angle_l), counts(angle_r), counts(angle_l), counts(angle_r)};
    return r;
  };
  WheelUpdate u = odo.add(reading());
  for (const Leg& leg : legs) {
    const int steps = static_cast<int>(std::lround(leg.seconds * 50));
    for (int i = 0; i < steps; ++i) {
      t += 0.02;
      angle_l += leg.left_m_s * 0.02 / kRadius;
      angle_r += leg.right_m_s * 0.02 / kRadius;
      u = odo.add(reading());
    }
  }
  return u;
}

TEST(WheelOdometry, AStraightRunIsItsLength) {
  WheelOdometry odo;
  EXPECT_NEAR(odo.distance_per_count_m(), 2 * core::kPi * 0.1 / 1633, 1e-15);
  const WheelUpdate u = drive(odo, {{4.0, 0.5, 0.5}});
  EXPECT_NEAR(u.x_m, 2.0, odo.distance_per_count_m());
  EXPECT_NEAR(u.y_m, 0.0, 1e-12);
  EXPECT_NEAR(u.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(u.v_m_s, 0.5, 0.5 * 0.01);
}

TEST(WheelOdometry, ArcsAndTurnsOnTheSpotEndWhereTheGeometrySays) {
  WheelOdometry odo;
  // A quarter circle of radius 2 m to the left at 0.5 m/s: wheels at radii 1.75 and 2.25 m.
  const double R = 2.0, phi = core::kPi / 2, T = 6.28, v = R * phi / T;  // T: whole steps
  const double wl = v * (R - kTrack / 2) / R, wr = v * (R + kTrack / 2) / R;
  WheelUpdate u = drive(odo, {{T, wl, wr}});
  const double tol = 3 * odo.distance_per_count_m();
  EXPECT_NEAR(u.heading_rad, phi, 2 * tol / kTrack);
  EXPECT_NEAR(u.x_m, R * std::sin(phi), 0.005);
  EXPECT_NEAR(u.y_m, R * (1 - std::cos(phi)), 0.005);
  EXPECT_NEAR(u.yaw_rate_rad_s, v / R, 0.02);
  // Then a turn on the spot of -90 degrees, and 1 m straight on: along +x from (2, 2).
  const double spin = (kTrack / 2) * (core::kPi / 2) / 1.6;  // side speed: 1.6 s turn
  WheelOdometry odo2;
  u = drive(odo2, {{T, wl, wr}, {1.6, spin, -spin}, {2.0, 0.5, 0.5}});
  EXPECT_NEAR(u.heading_rad, 0.0, 0.005);
  EXPECT_NEAR(u.x_m, 3.0, 0.01);
  EXPECT_NEAR(u.y_m, 2.0, 0.01);
  const core::Pose T_ob = u.T_odom_body();
  EXPECT_NEAR(T_ob.translation().x(), 3.0, 0.01);
}

TEST(WheelOdometry, SkidSteerExpansionAndSlipScaleTurnsAndDistance) {
  WheelOdometryOptions o;
  o.track_expansion = 1.6;
  o.longitudinal_slip = 0.1;
  WheelOdometry odo(o);
  // Wheels at +-0.2 m/s for 5 s: the body turns (1 - s) * 0.4 / (chi B) rad/s.
  const WheelUpdate u = drive(odo, {{5.0, -0.2, 0.2}, {2.0, 0.3, 0.3}});
  const double turn = 0.9 * 0.4 / (1.6 * 0.5) * 5.0;
  EXPECT_NEAR(u.heading_rad, turn, 0.002);
  EXPECT_NEAR(u.x_m, 0.9 * 0.6 * std::cos(turn), 0.003);
  EXPECT_NEAR(u.y_m, 0.9 * 0.6 * std::sin(turn), 0.003);
}

TEST(WheelOdometry, RejectsTimeGoingBackwards) {
  WheelOdometry odo;
  odo.add({1.0, {0, 0, 0, 0}});
  EXPECT_THROW(odo.add({1.0, {1, 1, 1, 1}}), core::InputError);
}

}  // namespace
}  // namespace thicket::odometry
