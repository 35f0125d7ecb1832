// Flow odometry against analytic truth: frames are exact perspective warps of a random ground
// texture for a known camera motion over the plane z = 0, the gyro reads the true rate and
// the sonar the true range, so every expected velocity is known.
#include "thicket/odometry/flow_odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "thicket/core/errors.h"

namespace thicket::odometry {
namespace {

using core::Mat3;
using core::Pose;
using core::Vec3;

constexpr double kGsdM = 0.006;  // ground texture: metres per texel
constexpr int kTextureSide = 2048;

const cv::Mat& ground_texture() {
  static const cv::Mat tex = [] {
    cv::Mat t(kTextureSide, kTextureSide, CV_8UC1);
    cv::RNG rng(11);
    rng.fill(t, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(t, t, cv::Size(0, 0), 1.5);
    cv::normalize(t, t, 0, 255, cv::NORM_MINMAX);
    return t;
  }();
  return tex;
}

core::CameraOptions down_camera_options() {
  core::CameraOptions c;
  c.mount_xyz_m = {0.0, 0.0, -0.05};
  c.mount_pitch_deg = 90.0;
  return c;
}

// The view of the ground texture (centred on the world origin) from a camera pose.
cv::Mat render(const core::PinholeCamera& cam, const Pose& T_world_camera) {
  const auto& k = cam.intrinsics();
  Eigen::Matrix3d K;
  K << k.fx_px, 0, k.cx_px - 0.5, 0, k.fy_px, k.cy_px - 0.5, 0, 0, 1;  // OpenCV pixels
  const Pose T_cw = T_world_camera.inverse();
  Eigen::Matrix3d P;  // world (X, Y, 1) on z = 0 to image
  P.col(0) = T_cw.linear().col(0);
  P.col(1) = T_cw.linear().col(1);
  P.col(2) = T_cw.translation();
  Eigen::Matrix3d A;  // texel (u, v, 1) to world (X, Y, 1); texel centres at integers
  const double o = 0.5 * kTextureSide;
  A << kGsdM, 0, -o * kGsdM, 0, -kGsdM, o * kGsdM, 0, 0, 1;
  const Eigen::Matrix3d H = K * P * A;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::Mat out;
  cv::warpPerspective(ground_texture(), out, Hcv, cv::Size(k.width_px, k.height_px),
                      cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

// A motion of the body: pose and body rate at t.
struct Motion {
  std::function<Pose(double)> T_world_body;
  std::function<Vec3(double)> omega_body;
  std::function<Vec3(double)> a_world = [](double) { return Vec3::Zero(); };
};

struct RunOptions {
  double rate_hz = 120;
  double seconds = 0.5;
  double range_scale = 1.0;                             // sonar reads the true range times this
  std::function<bool(double)> sonar_valid;              // default: always
  std::function<bool(int)> drop_frame;                  // default: none
  std::function<cv::Mat(int, const cv::Mat&)> corrupt;  // replace frame i (default: none)
};

struct Flight {
  std::vector<FlowUpdate> updates;
  Pose T_world_body_start, T_world_body_end;
};

Flight run(FlowOdometry& odo, const core::PinholeCamera& cam, const Motion& m,
           const RunOptions& o) {
  Flight r;
  int k_imu = 0, k_sonar = 0;  // sample times are k / rate, exactly
  const int frames = static_cast<int>(std::lround(o.seconds * o.rate_hz)) + 1;
  r.T_world_body_start = m.T_world_body(0);
  for (int i = 0; i < frames; ++i) {
    const double t = i / o.rate_hz;
    for (double t_imu = 0; (t_imu = k_imu / 500.0) <= t + 1e-9; ++k_imu) {
      core::ImuSample s;
      s.t_s = t_imu;
      s.gyro_rad_s = m.omega_body(t_imu);
      s.accel_m_s2 =
          m.T_world_body(t_imu).linear().transpose() * (m.a_world(t_imu) + Vec3(0, 0, 9.81));
      odo.add_imu(s);
    }
    for (double t_sonar = 0; (t_sonar = k_sonar / 20.0) <= t + 1e-9; ++k_sonar) {
      const Pose T = m.T_world_body(t_sonar);
      core::SonarReading s;
      s.t_s = t_sonar;
      const Vec3 down = -T.linear().col(2);
      s.range_m = o.range_scale * T.translation().z() / -down.z();
      s.valid = !o.sonar_valid || o.sonar_valid(t_sonar);
      odo.add_sonar(s);
    }
    if (o.drop_frame && o.drop_frame(i)) continue;
    const Pose T = m.T_world_body(t);
    cv::Mat image = render(cam, T * cam.T_body_camera());
    if (o.corrupt) image = o.corrupt(i, image);
    if (auto u = odo.add_frame(t, image)) r.updates.push_back(*u);
    r.T_world_body_end = T;
  }
  return r;
}

Motion translation(const Vec3& p0, const Vec3& v, double yaw_rad = 0, double pitch_rad = 0) {
  return {[=](double t) { return core::pose_from_xyz_ypr(p0 + v * t, yaw_rad, pitch_rad, 0); },
          [](double) { return Vec3::Zero(); }};
}

// Velocity of the body in the odometry frame, which starts aligned with the body's heading.
Vec3 in_heading_frame(const Vec3& v_world, double yaw_rad) {
  return Eigen::AngleAxisd(-yaw_rad, Vec3::UnitZ()) * v_world;
}

TEST(FlowOdometry, PureTranslationGivesTheVelocity) {
  const core::PinholeCamera cam(down_camera_options());
  for (const double yaw : {0.0, 0.7}) {
    FlowOdometry odo({}, cam);
    const Vec3 v(1.2, -0.6, 0.0);
    const Flight r = run(odo, cam, translation({0, 0, 1.55}, v, yaw), {});
    ASSERT_EQ(r.updates.size(), 60u);
    const Vec3 v_odom = in_heading_frame(v, yaw);
    for (const auto& u : r.updates) {
      EXPECT_EQ(u.quality, Quality::kOk) << u.t_s;
      EXPECT_EQ(u.tracked, 64);
      EXPECT_NEAR(u.height_m, 1.5, 1e-6);
      EXPECT_NEAR((u.v_odom_m_s - v_odom).norm(), 0, 0.02 * v.norm()) << u.v_odom_m_s.transpose();
    }
    // The flow in pixels: f * v * dt / h along the image axes (image up = body forward).
    const double f = cam.intrinsics().fx_px, dt = 1.0 / 120;
    const Vec3 v_body = in_heading_frame(v, yaw);
    EXPECT_NEAR(r.updates.back().flow_px.y(), f * v_body.x() * dt / 1.5, 0.03);
    EXPECT_NEAR(r.updates.back().flow_px.x(), f * v_body.y() * dt / 1.5, 0.03);
    const Vec3 travelled = odo.T_odom_body().translation();
    EXPECT_NEAR((travelled - v_odom * 0.5).norm(), 0, 0.01 * v.norm() * 0.5);
  }
}

TEST(FlowOdometry, PureRotationGivesAboutZeroVelocityAfterDerotation) {
  const core::PinholeCamera cam(down_camera_options());
  const Vec3 w(core::deg_to_rad(20), core::deg_to_rad(-15), core::deg_to_rad(10));
  const Motion spin{[&](double t) {
                      Pose T = Pose::Identity();
                      T.translation() = Vec3(0, 0, 1.55);
                      T.linear() =
                          Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
                      return T;
                    },
                    [&](double) { return w; }};
  double worst_with = 0, least_without = 1e9;
  for (const bool derotate : {true, false}) {
    FlowOdometryOptions o;
    o.derotate = derotate;
    FlowOdometry odo(o, cam);
    const Flight r = run(odo, cam, spin, {});
    for (const auto& u : r.updates) {
      ASSERT_EQ(u.quality, Quality::kOk);
      if (derotate) worst_with = std::max(worst_with, u.v_odom_m_s.norm());
      if (!derotate) least_without = std::min(least_without, u.v_odom_m_s.norm());
    }
  }
  // The rotation's apparent speed is about height * rate = 1.5 m * 0.44 rad/s.
  EXPECT_LT(worst_with, 0.03);
  EXPECT_GT(least_without, 0.3);
}

TEST(FlowOdometry, TheSonarScalesTheVelocity) {
  const core::PinholeCamera cam(down_camera_options());
  const Vec3 v(1.0, 0.0, 0.0);
  double speed[2];
  for (int k = 0; k < 2; ++k) {
    FlowOdometry odo({}, cam);
    RunOptions o;
    o.range_scale = k == 0 ? 1.0 : 2.0;
    const Flight r = run(odo, cam, translation({0, 0, 1.55}, v), o);
    speed[k] = r.updates.back().v_odom_m_s.x();
    EXPECT_NEAR(r.updates.back().height_m, k == 0 ? 1.5 : 3.05, 1e-6);
  }
  EXPECT_NEAR(speed[0], 1.0, 0.02);
  // Camera heights 1.5 m and 2 * 1.55 - 0.05 = 3.05 m.
  EXPECT_NEAR(speed[1] / speed[0], 3.05 / 1.5, 0.01);
}

TEST(FlowOdometry, ATiltedBodyUsesTheTiltCorrectedHeight) {
  const core::PinholeCamera cam(down_camera_options());
  const Vec3 v(1.0, 0.5, 0.0);
  const double pitch = core::deg_to_rad(12);  // nose down, as when accelerating
  FlowOdometry odo({}, cam);
  const Flight r = run(odo, cam, translation({0, 0, 1.55}, v, 0, pitch), {});
  const FlowUpdate& u = r.updates.back();
  EXPECT_EQ(u.quality, Quality::kOk);
  // The sonar reads 1.55 / cos(12 deg) = 1.585 m along the tilted body axis.
  EXPECT_NEAR(u.height_m, 1.55 - 0.05 * std::cos(pitch), 1e-3);
  EXPECT_NEAR((u.v_odom_m_s - v).norm(), 0, 0.02);
}

// Moves at `v` for the first `good` frames, then gets frames that `bad` makes of them.
Flight move_then(FlowOdometry& odo, const core::PinholeCamera& cam, int good,
                 std::function<cv::Mat(int, const cv::Mat&)> bad) {
  RunOptions o;
  o.corrupt = [=](int i, const cv::Mat& img) { return i < good ? img : bad(i, img); };
  return run(odo, cam, translation({0, 0, 1.55}, {1.0, 0.0, 0.0}), o);
}

TEST(FlowOdometry, TheDecayBehavesAsConfigured) {
  const core::PinholeCamera cam(down_camera_options());
  for (const double decay : {0.5, 0.9}) {
    FlowOdometryOptions opts;
    opts.decay = decay;
    opts.max_inertial_s = 0;  // no carrying by the IMU: the decay starts at once
    FlowOdometry odo(opts, cam);
    // Unrelated random frames: flow vectors scatter (high variance).
    const Flight r = move_then(odo, cam, 20, [](int i, const cv::Mat& img) {
      cv::Mat noise(img.size(), CV_8UC1);
      cv::RNG rng(100 + i);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
      cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
      return noise;
    });
    ASSERT_EQ(r.updates.size(), 60u);
    const int last_good = 18;  // update i compares frames i and i + 1
    ASSERT_EQ(r.updates[last_good].quality, Quality::kOk);
    const Vec3 v0 = r.updates[last_good].v_odom_m_s;
    EXPECT_NEAR(v0.x(), 1.0, 0.02);
    for (std::size_t i = last_good + 1; i < r.updates.size(); ++i) {
      const FlowUpdate& u = r.updates[i];
      EXPECT_EQ(u.quality, Quality::kHighVariance) << i;
      EXPECT_EQ(u.correlation, 0) << i;  // the whole image did not align either
      EXPECT_GT(u.whole_image_ms, 0) << i;
      const double expected = std::pow(decay, static_cast<double>(i - last_good));
      EXPECT_NEAR(u.v_odom_m_s.x(), v0.x() * expected, 1e-12) << i;
      const Vec3 step = u.T_odom_body.translation() - r.updates[i - 1].T_odom_body.translation();
      EXPECT_NEAR(step.x(), u.v_odom_m_s.x() * u.dt_s, 1e-12);
    }
  }
}

TEST(FlowOdometry, TexturelessGroundGivesLowTextureAndADecayingVelocityNeverNaN) {
  const core::PinholeCamera cam(down_camera_options());
  FlowOdometryOptions opts;
  opts.decay = 0.8;
  opts.max_inertial_s = 0;
  FlowOdometry odo(opts, cam);
  const Flight r = move_then(odo, cam, 20, [](int, const cv::Mat& img) {
    return cv::Mat(img.size(), CV_8UC1, cv::Scalar(128));
  });
  double previous = r.updates[18].v_odom_m_s.norm();
  EXPECT_GT(previous, 0.9);
  for (std::size_t i = 19; i < r.updates.size(); ++i) {
    const FlowUpdate& u = r.updates[i];
    // Update 19 tracks from the last textured frame into the blank one; from there on both
    // frames are blank.
    EXPECT_NE(u.quality, Quality::kOk) << i;
    if (i > 19) {
      EXPECT_EQ(u.quality, Quality::kLowTexture) << i;
      EXPECT_EQ(u.features, Quality::kLowTexture) << i;
      EXPECT_EQ(u.grid_points, 0);  // a flat frame offers no feature
      EXPECT_EQ(u.tracked, 0);
      EXPECT_NEAR(u.since_measured_s, (static_cast<double>(i) - 18) / 120, 1e-9);
    }
    EXPECT_TRUE(u.v_odom_m_s.allFinite());
    EXPECT_TRUE(u.T_odom_body.matrix().allFinite());
    EXPECT_TRUE(std::isfinite(u.flow_std_px));
    EXPECT_NEAR(u.v_odom_m_s.norm(), 0.8 * previous, 1e-12);
    previous = u.v_odom_m_s.norm();
  }
}

TEST(FlowOdometry, SonarOutOfRangeGivesNoRangeUntilAGoodReading) {
  const core::PinholeCamera cam(down_camera_options());
  FlowOdometry odo({}, cam);
  RunOptions o;
  o.sonar_valid = [](double t) { return t < 0.12 || t > 0.33; };  // readings at 0.15..0.3 bad
  const Flight r = run(odo, cam, translation({0, 0, 1.55}, {1.0, 0.0, 0.0}), o);
  int no_range = 0;
  for (const auto& u : r.updates) {
    // The frame at 0.35 s has a height again, but the previous one had none.
    const bool bad = u.t_s >= 0.15 - 1e-9 && u.t_s < 0.35 + 1e-9;
    if (bad) ++no_range;
    // Without a scale nothing is measured; the IMU carries the velocity over the gap.
    EXPECT_EQ(u.features, bad ? Quality::kNoRange : Quality::kOk) << u.t_s;
    EXPECT_EQ(u.quality, bad ? Quality::kInertial : Quality::kOk) << u.t_s;
    EXPECT_NEAR(u.v_odom_m_s.x(), 1.0, 0.02) << u.t_s;
  }
  EXPECT_GT(no_range, 20);
  EXPECT_NEAR(r.updates.back().v_odom_m_s.x(), 1.0, 0.02);

  // A reading beyond odometry.flow.max_range_m is no range as well.
  FlowOdometry far({}, cam);
  RunOptions o2;
  o2.range_scale = 4.0;  // 6.2 m > 5 m
  const Flight r2 = run(far, cam, translation({0, 0, 1.55}, {1.0, 0.0, 0.0}), o2);
  for (const auto& u : r2.updates) {
    // Never measured: there is no velocity for the IMU to carry.
    EXPECT_EQ(u.features, Quality::kNoRange);
    EXPECT_EQ(u.quality, Quality::kNoRange) << u.t_s;
  }
}

TEST(FlowOdometry, ADroppedFrameIsSurvived) {
  const core::PinholeCamera cam(down_camera_options());
  FlowOdometry odo({}, cam);
  RunOptions o;
  o.drop_frame = [](int i) { return i == 30 || i == 41 || i == 42; };
  const Vec3 v(1.5, 0.5, 0.0);
  const Flight r = run(odo, cam, translation({0, 0, 1.55}, v), o);
  ASSERT_EQ(r.updates.size(), 57u);
  int long_gaps = 0;
  for (const auto& u : r.updates) {
    EXPECT_EQ(u.quality, Quality::kOk) << u.t_s;
    EXPECT_NEAR((u.v_odom_m_s - v).norm(), 0, 0.03) << u.t_s;
    if (u.dt_s > 1.5 / 120) ++long_gaps;
  }
  EXPECT_EQ(long_gaps, 2);
  EXPECT_NEAR((odo.T_odom_body().translation() - v * 0.5).norm(), 0, 0.01);
}

TEST(FlowOdometry, RejectsBadFramesAndGridsThatDoNotFit) {
  const core::PinholeCamera cam(down_camera_options());
  FlowOdometry odo({}, cam);
  EXPECT_THROW(odo.add_frame(0, cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))), core::InputError);
  EXPECT_THROW(odo.add_frame(0, cv::Mat(240, 320, CV_32FC1, cv::Scalar(0))), core::InputError);
  EXPECT_FALSE(odo.add_frame(0, cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))).has_value());
  EXPECT_THROW(odo.add_frame(0, cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))), core::InputError);
  FlowOdometryOptions big;
  big.grid_rows = 20;
  EXPECT_THROW(FlowOdometry(big, cam), core::InputError);
  EXPECT_STREQ(to_string(Quality::kLowTexture), "low_texture");
  EXPECT_STREQ(to_string(Quality::kNoRange), "no_range");
  EXPECT_STREQ(to_string(Quality::kWholeImage), "whole_image");
  EXPECT_STREQ(to_string(Quality::kInertial), "inertial");
  EXPECT_TRUE(measured(Quality::kWholeImage));
  EXPECT_FALSE(measured(Quality::kInertial));
}

TEST(AttitudeFilter, StartsLevelFromGravityAndIntegratesTheGyro) {
  AttitudeFilterOptions o;
  o.gravity_gain_1_s = 0;
  AttitudeFilter f(o);
  const Mat3 R0 = core::rotation_from_ypr(0.4, 0.1, -0.2);
  const Vec3 w(0.3, -0.2, 0.5);
  for (int i = 0; i <= 500; ++i) {
    const double t = i / 500.0;
    const Mat3 R = R0 * Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
    f.add({t, w, R.transpose() * Vec3(0, 0, 9.81)});
  }
  // Roll and pitch from gravity, yaw 0: the start tilt is R0's.
  const Mat3 R1 = f.R_odom_body(1.0);
  const Mat3 R_true = R0 * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  EXPECT_NEAR((R1.transpose() * Vec3::UnitZ() - R_true.transpose() * Vec3::UnitZ()).norm(), 0,
              1e-6);
  const Mat3 dR = f.gyro_rotation(0.25).transpose() * f.gyro_rotation(1.0);
  EXPECT_NEAR((dR - rotation_exp(0.75 * w)).norm(), 0, 1e-9);
  EXPECT_NEAR((f.gyro_rotation(1.01) - f.gyro_rotation(1.0) * rotation_exp(0.01 * w)).norm(), 0,
              1e-12);
}

TEST(AttitudeFilter, GravityPullsADriftingTiltBack) {
  AttitudeFilterOptions o;
  o.gravity_gain_1_s = 1.0;
  AttitudeFilter f(o);
  const Vec3 bias(0.01, 0, 0);  // the body stays level; the gyro reads a bias
  for (int i = 0; i <= 10000; ++i) f.add({i / 500.0, bias, Vec3(0, 0, 9.81)});
  const double tilt = std::acos(f.R_odom_body(20.0)(2, 2));
  EXPECT_NEAR(tilt, 0.01 / 1.0, 1e-3);  // steady state bias / gain, not 0.2 rad of drift
}

}  // namespace
}  // namespace thicket::odometry

namespace thicket::odometry {
namespace {

TEST(FlowOdometry, GyroCalibrationAtRestRemovesTheBias) {
  const core::PinholeCamera cam(down_camera_options());
  const Vec3 bias(0.02, -0.01, 0.03);
  FlowOdometry odo({}, cam);
  std::vector<core::ImuSample> at_rest;
  for (int i = 0; i < 100; ++i) at_rest.push_back({-0.2 + i / 500.0, bias, Vec3(0, 0, 9.81)});
  EXPECT_NEAR((odo.calibrate_gyro(at_rest) - bias).norm(), 0, 1e-12);
  EXPECT_THROW(odo.calibrate_gyro({}), core::InputError);
  // Level and still afterwards: with the bias taken off, the attitude stays level and heading 0.
  for (int i = 0; i <= 1000; ++i) odo.add_imu({i / 500.0, bias, Vec3(0, 0, 9.81)});
  const cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(0));
  odo.add_frame(2.0, grey);
  EXPECT_NEAR((odo.T_odom_body().linear() - Mat3::Identity()).norm(), 0, 1e-9);
}

// A gyro whose yaw bias the calibration missed (or one that stepped in flight): the rotation
// the de-rotated flow keeps brings the bias estimate to it, and the heading stops drifting.
TEST(FlowOdometry, TheFlowFindsTheGyroBiasAboutTheCameraAxis) {
  const core::PinholeCamera cam(down_camera_options());
  const double bias_z = 0.03;
  auto flight = [&](double tau_s) {
    FlowOdometryOptions o;
    o.gyro_bias_tau_s = tau_s;
    FlowOdometry odo(o, cam);
    Motion m = translation({0, 0, 1.55}, Vec3(1.0, 0.3, 0));
    m.omega_body = [&](double) { return Vec3(0, 0, bias_z); };  // still, but the gyro turns
    RunOptions r;
    r.rate_hz = 60;
    r.seconds = 8;
    run(odo, cam, m, r);
    const Vec3 x = odo.T_odom_body().linear().col(0);
    return std::pair<double, double>(odo.gyro_bias_rad_s().z(), std::atan2(x.y(), x.x()));
  };
  const auto [found, yaw_with] = flight(2.0);
  EXPECT_NEAR(found, bias_z, 0.1 * bias_z);
  const auto [none, yaw_without] = flight(0.0);
  EXPECT_EQ(none, 0.0);
  EXPECT_NEAR(yaw_without, 8 * bias_z, 0.01);  // the whole bias integrated
  EXPECT_LT(std::abs(yaw_with), 0.5 * std::abs(yaw_without));
}

TEST(FlowOdometry, TheGyroCheckReportsABiasAndNotATiltedCamerasTranslation) {
  const core::PinholeCamera cam(down_camera_options());
  auto flight = [&](double bias_z, double pitch_rad, const Vec3& v) {
    FlowOdometry odo({}, cam);
    Motion m = translation({0, 0, 1.55}, v, 0, pitch_rad);
    m.omega_body = [=](double) { return Vec3(0, 0, bias_z); };  // 0: the gyro reads true
    RunOptions r;
    r.rate_hz = 60;
    r.seconds = 8;
    run(odo, cam, m, r);
    return std::pair<double, bool>(odo.flow_turn_rate_rad_s(), odo.gyro_disagrees());
  };
  const auto [biased, alarm] = flight(0.03, 0.0, Vec3(1.0, 0.3, 0));
  EXPECT_NEAR(std::abs(biased), 0.03, 0.2 * 0.03);
  EXPECT_TRUE(alarm);
  const auto [level, level_alarm] = flight(0.0, 0.0, Vec3(1.0, 0.3, 0));
  EXPECT_LT(std::abs(level), 0.005);
  EXPECT_FALSE(level_alarm);
  // Pitched 9 degrees at 2 m/s: the shear of the translation is no turn.
  const auto [tilted, tilted_alarm] = flight(0.0, 0.15, Vec3(2.0, 0.0, 0));
  EXPECT_LT(std::abs(tilted), 0.01);
  EXPECT_FALSE(tilted_alarm);
}

TEST(FlowOdometry, DefaultsAreValidAndDirectlyBuiltOptionsMeetTheConfigRules) {
  const core::PinholeCamera cam(down_camera_options());
  EXPECT_NO_THROW(FlowOdometry({}, cam));
  FlowOdometryOptions o;
  o.window_px = 14;
  try {
    FlowOdometry odo(o, cam);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "odometry.flow.window_px: must be odd");
  }
}

}  // namespace
}  // namespace thicket::odometry

namespace thicket::odometry {
namespace {

// The ground texture at a few per cent of its contrast, around mid grey.
cv::Mat faint(const cv::Mat& img, double contrast) {
  cv::Mat out;
  img.convertTo(out, CV_8UC1, contrast, 128.0 * (1.0 - contrast));
  return out;
}

TEST(FlowOdometry, FeaturesAdaptToAFaintGround) {
  const core::PinholeCamera cam(down_camera_options());
  const Vec3 v(1.2, 0.4, 0.0);
  for (const double contrast : {1.0, 0.04}) {
    FlowOdometry odo({}, cam);
    RunOptions o;
    o.corrupt = [=](int, const cv::Mat& img) { return faint(img, contrast); };
    const Flight r = run(odo, cam, translation({0, 0, 1.55}, v), o);
    for (const auto& u : r.updates) {
      // Thresholds relative to the frame's strongest response: as many features on a ground
      // of 4 % contrast (about 10 grey levels) as on the full one.
      EXPECT_EQ(u.quality, Quality::kOk) << contrast << " " << u.t_s;
      EXPECT_GE(u.grid_points, FlowOdometryOptions{}.min_features);
      EXPECT_NEAR((u.v_odom_m_s - v).norm(), 0, 0.03) << contrast;
    }
    // The features are the strongest pixels of their cells, not the cell centres.
    const auto f = odo.features();
    ASSERT_FALSE(f.empty());
    int off_centre = 0;
    for (const auto& p : f) {
      double nearest = 1e9;
      for (const auto& g : odo.grid())
        nearest = std::min(nearest, static_cast<double>(std::hypot(p.x - g.x, p.y - g.y)));
      if (nearest > 1.5) ++off_centre;
    }
    EXPECT_GT(off_centre, static_cast<int>(f.size()) / 2);
  }
}

TEST(FlowOdometry, TheWholeImageMeasuresWhereTheFeaturesFail) {
  const core::PinholeCamera cam(down_camera_options());
  // On the frames as tracked, and smoothed further: the fine texture here would alias on a
  // pyramid level (a shift of 0.9 px came out 13 % too large at level 2), not when smoothed.
  for (const double sigma_px : {0.0, 3.0}) {
    FlowOdometryOptions opts;
    opts.min_tracked = 4096;  // the features never suffice
    opts.whole_image_smooth_sigma_px = sigma_px;
    FlowOdometry odo(opts, cam);
    const Vec3 v(1.0, -0.5, 0.0);
    const Flight r = run(odo, cam, translation({0, 0, 1.55}, v, 0.3), {});
    for (const auto& u : r.updates) {
      EXPECT_EQ(u.features, Quality::kLowTexture);
      ASSERT_EQ(u.quality, Quality::kWholeImage) << "sigma " << sigma_px << " at " << u.t_s;
      EXPECT_GT(u.correlation, 0.9);
      EXPECT_GT(u.whole_image_ms, 0);
      EXPECT_NEAR((u.v_odom_m_s - in_heading_frame(v, 0.3)).norm(), 0, 0.03)
          << "sigma " << sigma_px << " at " << u.t_s;
    }
    const Vec3 travelled = odo.T_odom_body().translation();
    EXPECT_NEAR((travelled - in_heading_frame(v, 0.3) * 0.5).norm(), 0, 0.01) << sigma_px;
  }
}

TEST(FlowOdometry, TheImuCarriesAnAcceleratingVelocityOverABlankStretchThenDecays) {
  const core::PinholeCamera cam(down_camera_options());
  FlowOdometryOptions opts;
  opts.max_inertial_s = 0.5;
  opts.decay = 0.9;
  FlowOdometry odo(opts, cam);
  // 1 m/s forward, accelerating sideways at 1 m/s^2 from t = 0.2 s.
  auto a = [](double t) { return Vec3(0, t > 0.2 ? 1.0 : 0.0, 0); };
  auto vel = [](double t) { return Vec3(1.0, std::max(0.0, t - 0.2), 0); };
  auto pos = [](double t) {
    const double s = std::max(0.0, t - 0.2);
    return Vec3(t, 0.5 * s * s, 1.55);
  };
  const Motion m{[=](double t) { return core::pose_from_xyz_ypr(pos(t), 0, 0, 0); },
                 [](double) { return Vec3::Zero(); }, a};
  RunOptions o;
  o.seconds = 1.2;
  o.corrupt = [](int i, const cv::Mat& img) {  // blank from 0.25 s on
    return i >= 30 ? cv::Mat(img.size(), CV_8UC1, cv::Scalar(128)) : img;
  };
  const Flight r = run(odo, cam, m, o);
  bool decayed = false;
  double carried_y = 0;
  for (const auto& u : r.updates) {
    if (u.t_s < 0.25 - 1e-9) {
      EXPECT_EQ(u.quality, Quality::kOk) << u.t_s;
    } else if (u.since_measured_s <= 0.5 + 1e-9) {
      // Carried: the accelerometer's change of velocity, within 6 cm/s (the attitude filter
      // takes a little of the sideways acceleration for tilt); held, it would be 0.5 m/s off.
      EXPECT_EQ(u.quality, Quality::kInertial) << u.t_s;
      EXPECT_NEAR((u.v_odom_m_s - vel(u.t_s)).norm(), 0, 0.06) << u.t_s;
      carried_y = u.v_odom_m_s.y();
    } else {
      EXPECT_EQ(u.quality, Quality::kLowTexture) << u.t_s;  // beyond the carry: the reason
      decayed = true;
    }
    EXPECT_TRUE(u.v_odom_m_s.allFinite());
  }
  EXPECT_GT(carried_y, 0.45);  // at 0.75 s the sideways speed is 0.55 m/s (at 0.25 s, 0.05)
  EXPECT_TRUE(decayed);
}

}  // namespace
}  // namespace thicket::odometry
