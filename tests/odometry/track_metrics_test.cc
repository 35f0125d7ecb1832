#include "thicket/odometry/track_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace thicket::odometry {
namespace {

using core::Vec3;

// A circle of radius 5 m at 1 m/s, heading along the tangent, sampled at 10 Hz for 20 s;
// the estimate is the same track scaled by `scale`, in an odometry frame turned by `yaw0`.
std::vector<TrackPoint> circle(double scale, double yaw0) {
  std::vector<TrackPoint> track;
  const core::Pose T_odom_world = core::pose_from_xyz_ypr({1, 2, 0}, yaw0, 0, 0);
  for (int i = 0; i <= 200; ++i) {
    const double t = i / 10.0, a = t / 5.0;
    TrackPoint p;
    p.t_s = t;
    p.T_world_body =
        core::pose_from_xyz_ypr({5 * std::sin(a), 5 * (1 - std::cos(a)), 1.5}, a, 0.05, 0);
    p.v_world_m_s = Vec3(std::cos(a), std::sin(a), 0);
    core::Pose est = p.T_world_body;
    est.translation() = Vec3(scale * est.translation().x(), scale * est.translation().y(), 1.5);
    p.T_odom_body = T_odom_world * est;
    p.v_odom_m_s = T_odom_world.linear() * (scale * p.v_world_m_s);
    track.push_back(p);
  }
  return track;
}

TEST(TrackMetrics, AnExactEstimateScoresZeroInAnyStartFrame) {
  const TrackMetrics m = evaluate_track(circle(1.0, 0.8), 3.0);
  EXPECT_EQ(m.rpe_windows, 171);  // starts 0..17 s
  EXPECT_NEAR(m.rpe_pct, 0, 1e-9);
  EXPECT_NEAR(m.drift_pct, 0, 1e-9);
  EXPECT_NEAR(m.velocity_rmse_m_s, 0, 1e-9);
  EXPECT_NEAR(m.path_length_m, 20.0, 0.01);  // chords of a circle: a hair under 20
}

TEST(TrackMetrics, AScaleErrorIsItsPercentage) {
  const TrackMetrics m = evaluate_track(circle(1.1, -0.3), 3.0);
  // Window displacement is a chord (shorter than the 3 m travelled): 10 % of the chord.
  const double chord = 2 * 5 * std::sin(0.3), pct = 100 * 0.1 * chord / 3.0;
  EXPECT_NEAR(m.rpe_pct, pct, 0.05);
  EXPECT_NEAR(m.velocity_rmse_m_s, 0.1, 1e-9);
  // The start poses aligned, the estimate is the track scaled by 1.1 about its start: the end
  // is off by 10 % of the chord from start to end, 2 * 5 * sin(2) after 4 rad of the circle.
  EXPECT_NEAR(m.drift_pct, 100 * 0.1 * 2 * 5 * std::abs(std::sin(2.0)) / m.path_length_m, 1e-6);
}

}  // namespace
}  // namespace thicket::odometry
