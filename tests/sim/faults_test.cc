#include "thicket/sim/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/odometry/flow_odometry.h"
#include "vehicle_setup.h"

namespace thicket::sim {
namespace {

// Keeps what reaches the stack.
class Capture : public StackLink {
 public:
  const stack::FlightStackOptions& options() const override { return opts_; }
  void add_imu(const core::ImuSample& s) override { imu.push_back(s); }
  void add_range(const core::SonarReading& r) override { ranges.push_back(r); }
  void add_down_frame(const core::CameraFrame& f) override { down.push_back(f); }
  void add_pose(const core::PoseReading&) override {}
  void add_front_frame(const core::CameraFrame& f) override { front.push_back(f); }
  void add_depth(const core::DepthFrame&) override {}
  void add_points(const core::PointSet& p) override { points.push_back(p); }
  void set_goal(const planning::Goal&, core::Seconds) override {}
  void calibrate_gyro(const std::vector<core::ImuSample>&, core::Seconds) override {}
  void reset(const core::Pose&, core::Seconds) override {}
  stack::StackOutput step(core::Seconds) override { return {}; }
  core::Pose T_world_body_estimate() const override { return core::Pose::Identity(); }

  std::vector<core::ImuSample> imu;
  std::vector<core::SonarReading> ranges;
  std::vector<core::CameraFrame> down, front;
  std::vector<core::PointSet> points;

 private:
  stack::FlightStackOptions opts_;
};

core::CameraFrame grey_frame(double t_s) {
  core::CameraFrame f;
  f.t_s = t_s;
  f.image = cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(100));
  return f;
}

TEST(FaultSchedule, BurstsComeAtTheirRateAndLastTheirLength) {
  FaultOptions o;
  EXPECT_FALSE(FaultSchedule(o, 1).any());
  o.sonar_dropout = {6.0, 1.0};  // 6 per minute, 1 s each: 10 % of the time minus overlaps
  FaultSchedule a(o, 1), b(o, 1), c(o, 2);
  int on = 0, differ = 0;
  const int n = 60000;  // 600 s at 100 Hz
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k;
    const bool x = a.active(FaultKind::kSonarDropout, t);
    on += x;
    EXPECT_EQ(x, b.active(FaultKind::kSonarDropout, t));  // the same seed, the same bursts
    differ += x != c.active(FaultKind::kSonarDropout, t);
    EXPECT_FALSE(a.active(FaultKind::kFrontBlack, t));  // rate 0: never
  }
  // Gaps are exponential after each burst's end: a share of 1 / (1 + 10) on average.
  EXPECT_NEAR(static_cast<double>(on) / n, 1.0 / 11.0, 0.03);
  EXPECT_NEAR(static_cast<double>(a.bursts(FaultKind::kSonarDropout)), 600.0 / 11.0, 20.0);
  EXPECT_GT(differ, 0);
}

TEST(FaultyLink, EachFaultChangesOnlyItsMessages) {
  FaultOptions o;
  const FaultRate always{600.0, 1e3};  // on from the first instants, for the whole test
  o.front_black = always;
  o.down_saturated = always;
  o.sonar_spike = always;
  o.sonar_spike_m = 3.0;
  o.imu_bias_step = always;
  o.imu_bias_step_rad_s = 0.02;
  Capture inner;
  FaultyLink link(inner, o, 5);
  for (int k = 0; k < 100; ++k) {
    const double t = 1.0 + 0.01 * k;
    link.add_front_frame(grey_frame(t));
    link.add_down_frame(grey_frame(t));
    link.add_range({t, 1.5, true});
    link.add_imu({t, core::Vec3(0.1, 0, 0), core::Vec3(0, 0, 9.81)});
    link.add_points({t, {core::Vec3(1, 2, 3)}});
  }
  ASSERT_EQ(inner.front.size(), 100u);
  EXPECT_EQ(cv::countNonZero(inner.front.back().image.reshape(1)), 0);  // black
  ASSERT_EQ(inner.down.size(), 100u);
  EXPECT_EQ(cv::norm(inner.down.back().image, cv::NORM_INF), 255.0);
  EXPECT_EQ(cv::norm(inner.down.back().image - cv::Scalar::all(255), cv::NORM_INF), 0.0);
  int up = 0, down = 0;
  for (const auto& r : inner.ranges) {
    EXPECT_TRUE(r.valid);
    EXPECT_TRUE(r.range_m == 4.5 || r.range_m == 0.0) << r.range_m;  // 1.5 + 3, or clipped at 0
    (r.range_m > 1.5 ? up : down) += 1;
  }
  EXPECT_GT(up, 0);  // spikes of either sign
  EXPECT_GT(down, 0);
  // One step at the burst's start, kept: the same offset on every later sample.
  const core::Vec3 step = inner.imu.back().gyro_rad_s - core::Vec3(0.1, 0, 0);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(step[a]), 0.02, 1e-12);
  EXPECT_EQ(inner.imu[50].gyro_rad_s, inner.imu.back().gyro_rad_s);
  EXPECT_EQ(inner.points.size(), 100u);  // no stall asked for

  FaultOptions stall;
  stall.perception_stall = always;
  stall.front_dropped = always;
  stall.sonar_dropout = always;
  Capture quiet;
  FaultyLink stalled(quiet, stall, 5);
  for (int k = 0; k < 100; ++k) {
    const double t = 1.0 + 0.01 * k;
    stalled.add_front_frame(grey_frame(t));
    stalled.add_points({t, {core::Vec3(1, 2, 3)}});
    stalled.add_range({t, 1.5, true});
    stalled.add_down_frame(grey_frame(t));
  }
  EXPECT_TRUE(quiet.front.empty());
  EXPECT_TRUE(quiet.points.empty());
  ASSERT_EQ(quiet.ranges.size(), 100u);
  EXPECT_FALSE(quiet.ranges.back().valid);
  EXPECT_EQ(quiet.down.size(), 100u);  // untouched
  EXPECT_EQ(cv::norm(quiet.down.back().image, grey_frame(0).image, cv::NORM_INF), 0.0);
}

TEST(FaultOptions, DescribeBindsEveryKind) {
  FaultOptions o;
  core::ConfigSchema s;
  describe(s, "sim.faults", o);
  s.set("sim.faults.perception_stall.rate_per_min=2");
  s.set("sim.faults.sonar_spike.burst_s=0.2");
  EXPECT_EQ(o.perception_stall.rate_per_min, 2.0);
  EXPECT_EQ(o.sonar_spike.burst_s, 0.2);
  EXPECT_THROW(s.set("sim.faults.front_black.rate_per_min=-1"), core::ConfigError);
  EXPECT_EQ(s.entries().size(), 2u * kFaultKinds + 2u);
}

// The odometry's sonar gate: a reading far from the predicted height is refused and counted;
// the height stays where it was.
TEST(SonarGate, ASpikeIsRefusedAndTheHeightKept) {
  odometry::FlowOdometry odo(odometry::FlowOdometryOptions{}, test::down_camera());
  for (int k = 0; k < 10; ++k) odo.add_sonar({0.05 * k, 1.5, true});
  odo.add_sonar({0.5, 4.5, true});
  EXPECT_EQ(odo.sonar_spikes(), 1);
  ASSERT_TRUE(odo.height_m(0.5).has_value());
  EXPECT_NEAR(*odo.height_m(0.5), 1.5, 1e-6);
  odo.add_sonar({0.55, 1.52, true});  // a small change is taken
  EXPECT_EQ(odo.sonar_spikes(), 1);
  EXPECT_GT(*odo.height_m(0.55), 1.5);
}

}  // namespace
}  // namespace thicket::sim
