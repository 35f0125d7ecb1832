// The rig's IMU, sonar and downward frames into the flight stack's flow odometry, on flights
// over procedural ground (no trees), as `thicket odometry eval` renders it: the line path
// (level, 1.5 m up, with the autopilot's wobble) stepped at the control rate.
#include "thicket/sim/sensor_rig.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/sim/eval_paths.h"
#include "thicket/sim/flight_loop.h"
#include "vehicle_setup.h"

namespace thicket::sim {
namespace {

using test::down_camera;
using test::library;

using core::Vec3;

constexpr double kControlHz = 50.0;

const world::Forest& ground_only() {
  static const world::Forest f({}, world::Ground(world::GroundOptions{}, 3));
  return f;
}

// The rig's samples straight into a flight stack.
class DirectSink : public SensorSink {
 public:
  explicit DirectSink(stack::FlightStack& stack) : stack_(stack) {}
  void add_imu(const core::ImuSample& s) override { stack_.add_imu(s); }
  void add_range(const core::SonarReading& r) override { stack_.add_range(r); }
  void add_down_frame(const core::CameraFrame& f) override { stack_.add_down_frame(f); }

 private:
  stack::FlightStack& stack_;
};

// The rig and a flight stack estimating its pose from it (flow odometry), as in the loop.
struct Estimator {
  Estimator(const core::Pose& start, std::uint64_t seed, const SensorRigOptions& o = {})
      : rig(o, render::RenderOptions{}, down_camera(), ImuOptions{}, SonarOptions{}, true, seed),
        stack(options(), library(), down_camera()),
        sink(stack) {
    if (const auto at_rest = rig.at_rest(start); !at_rest.empty()) stack.calibrate_gyro(at_rest);
    stack.reset(start);
  }
  static stack::FlightStackOptions options() {
    stack::FlightStackOptions so;
    so.pose = stack::PoseSource::kFlowOdometry;
    return so;
  }
  void step(const VehicleState& s, double t) {
    rig.step(ground_only(), s, t, sink);
    t_s = t;
  }
  void reset(const core::Pose& T) {
    stack.reset(T);
    rig.restart();
  }
  core::Pose T_world_body() const { return stack.T_world_body(t_s); }
  long updates() const { return stack.odometry_updates(); }
  double ok_share() const { return stack.odometry_ok_share(); }

  SensorRig rig;
  stack::FlightStack stack;
  DirectSink sink;
  double t_s = 0;
};

double yaw_of(const core::Pose& T) { return std::atan2(T(1, 0), T(0, 0)); }

struct Errors {
  double final_m = 0, max_m = 0, max_yaw_deg = 0;
};

// Steps `est` at the control rate over [t0, t1] along truth(t); position and yaw errors.
template <typename Truth>
Errors fly(Estimator& est, Truth truth, double t0, double t1) {
  Errors e;
  for (long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) / kControlHz;
    if (t > t1 + 1e-9) break;
    const VehicleState s = truth(t);
    est.step(s, t);
    const core::Pose T = est.T_world_body();
    e.final_m = (T.translation() - s.T_world_body.translation()).norm();
    e.max_m = std::max(e.max_m, e.final_m);
    const double dyaw = std::abs(std::remainder(yaw_of(T) - yaw_of(s.T_world_body), 2 * core::kPi));
    e.max_yaw_deg = std::max(e.max_yaw_deg, core::rad_to_deg(dyaw));
  }
  return e;
}

TEST(SensorRig, StraightLevelFlightOf20mTracksTheTruth) {
  const EvalPath path(EvalPathKind::kLine, 2.0);
  Estimator est(path.state(0).T_world_body, 11);
  const Errors e = fly(
      est, [&](double t) { return path.state(t); }, 0.0, 10.0);
  std::printf("20 m line: final error %.3f m, max %.3f m, max yaw error %.2f deg, ok %.3f\n",
              e.final_m, e.max_m, e.max_yaw_deg, est.ok_share());
  EXPECT_EQ(est.rig.frames(), 201);  // 20 Hz over 10 s, both ends
  EXPECT_EQ(est.updates(), 200);
  EXPECT_GT(est.ok_share(), 0.95);
  // Measured (seeds 1-8 and 11): final 0.007-0.038 m, max 0.080 m (the first 40 ms, before
  // the second frame gives a velocity), yaw 0.04-0.16 deg. A stale estimate is 20 m off.
  EXPECT_LT(e.final_m, 0.2);
  EXPECT_LT(e.max_m, 0.25);
  EXPECT_LT(e.max_yaw_deg, 1.0);
  EXPECT_NEAR(est.T_world_body().translation().x(), 20.0, 0.2);
}

TEST(SensorRig, StepInterpolatesTheTruthBetweenSteps) {
  // Without wobble the line is linear in time: stepping at 50 Hz (interpolated) and advancing
  // on the path itself sample the same motion.
  EvalPathOptions po;
  po.wobble_deg = 0;
  const EvalPath path(EvalPathKind::kLine, 2.0, po);
  Estimator stepped(path.state(0).T_world_body, 5);
  Estimator advanced(path.state(0).T_world_body, 5);
  for (long k = 0; k <= 150; ++k) {
    const double t = static_cast<double>(k) / kControlHz;
    stepped.step(path.state(t), t);
    advanced.rig.advance(
        ground_only(), [&](double ts) { return path.state(ts); }, t, advanced.sink);
    advanced.t_s = t;
  }
  EXPECT_EQ(stepped.rig.frames(), advanced.rig.frames());
  EXPECT_LT((stepped.T_world_body().translation() - advanced.T_world_body().translation()).norm(),
            1e-3);
  EXPECT_GT(stepped.T_world_body().translation().x(), 5.0);
}

TEST(SensorRig, SameSeedSameEstimate) {
  const EvalPath path(EvalPathKind::kLine, 2.0);
  auto run = [&](std::uint64_t seed) {
    Estimator est(path.state(0).T_world_body, seed);
    fly(
        est, [&](double t) { return path.state(t); }, 0.0, 2.0);
    return est.T_world_body();
  };
  const core::Pose a = run(21), b = run(21), c = run(22);
  EXPECT_TRUE(a.matrix() == b.matrix());
  EXPECT_FALSE(a.matrix() == c.matrix());
}

TEST(SensorRig, ResetReanchorsOnThePoseGiven) {
  const EvalPath path(EvalPathKind::kLine, 2.0);
  Estimator est(path.state(0).T_world_body, 11);
  fly(
      est, [&](double t) { return path.state(t); }, 0.0, 3.0);
  const long frames_before = est.rig.frames(), updates_before = est.updates();
  // Put back elsewhere, turned left by 30 degrees; the same flight from there.
  const core::Pose T_put = core::pose_from_xyz_ypr(Vec3(40, 10, 0), core::deg_to_rad(30), 0, 0);
  const double t_reset = 3.5;
  auto truth = [&](double t) {
    VehicleState s = path.state(t - t_reset);
    s.T_world_body = T_put * s.T_world_body;
    s.v_world_m_s = T_put.linear() * s.v_world_m_s;
    s.a_world_m_s2 = T_put.linear() * s.a_world_m_s2;
    return s;
  };
  const core::Pose T_start = truth(t_reset).T_world_body;
  est.reset(T_start);
  EXPECT_TRUE(est.T_world_body().isApprox(T_start));
  const Errors e = fly(est, truth, t_reset, t_reset + 4.0);
  std::printf("after reset (8 m): final error %.3f m, max %.3f m, max yaw error %.2f deg\n",
              e.final_m, e.max_m, e.max_yaw_deg);
  // 81 frames after the reset; the first only starts tracking again.
  EXPECT_EQ(est.rig.frames() - frames_before, 81);
  EXPECT_EQ(est.updates() - updates_before, 80);
  // Measured: final 0.005 m, max 0.080 m (again the first 40 ms), yaw 0.03 deg.
  EXPECT_LT(e.max_m, 0.25);
  EXPECT_LT(e.max_yaw_deg, 1.0);
}

TEST(SensorRig, AtRestSamplesCalibrateTheGyroBias) {
  const EvalPath path(EvalPathKind::kLine, 2.0);
  SensorRig rig({}, render::RenderOptions{}, down_camera(), ImuOptions{}, SonarOptions{}, false, 4);
  const auto at_rest = rig.at_rest(path.state(0).T_world_body);
  ASSERT_EQ(at_rest.size(), 2u * static_cast<std::size_t>(ImuOptions{}.rate_hz));
  EXPECT_LT(at_rest.back().t_s, 0.0);
  // 1000 samples at rest: the mean's error is the white noise over sqrt(1000), about 0.1 of
  // the initial bias spread (5 mrad/s).
  odometry::FlowOdometry odo({}, down_camera());
  const Vec3 bias = odo.calibrate_gyro(at_rest);
  EXPECT_LT((bias - rig.imu().gyro_bias_rad_s()).norm(), 1e-3);
  EXPECT_GT(rig.imu().gyro_bias_rad_s().norm(), 1e-3);
  SensorRigOptions none;
  none.gyro_calibration_s = 0;
  SensorRig raw(none, render::RenderOptions{}, down_camera(), ImuOptions{}, SonarOptions{}, false,
                4);
  EXPECT_TRUE(raw.at_rest(path.state(0).T_world_body).empty());
}

TEST(SensorRig, DescribeRegistersEveryFieldWithRules) {
  SensorRigOptions o;
  core::ConfigSchema s;
  describe(s, "sim.sensor_rig", o);
  EXPECT_EQ(s.entries().size(), 2u);
  EXPECT_NO_THROW(s.validate());
  s.set("sim.sensor_rig.camera_rate_hz=30");
  EXPECT_EQ(o.camera_rate_hz, 30.0);
  o.camera_rate_hz = 0;
  EXPECT_THROW(s.validate(), core::ConfigError);
}

}  // namespace
}  // namespace thicket::sim
