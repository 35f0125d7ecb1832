#include "thicket/render/camera_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/opencv_threads.h"

namespace thicket::render {
namespace {

const core::PinholeCamera& camera() {
  static const core::PinholeCamera cam{core::CameraOptions{}};  // 320 x 240, 75 deg
  return cam;
}

cv::Mat far_depth() {
  return cv::Mat(240, 320, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
}

// Only the effect under test: the others off.
CameraProfileOptions bare() {
  CameraProfileOptions o;
  o.profile = "realistic";
  o.blur_samples = 1;
  o.vignetting = 0;
  o.min_gain = o.max_gain = 1;
  o.electrons_per_dn = 1e5;
  o.read_noise_dn = 0;
  o.jpeg_quality = 0;
  return o;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(CameraProfile, CleanPassesTheRenderThrough) {
  cv::Mat bgr(240, 320, CV_8UC3);
  cv::randu(bgr, 0, 256);
  const CameraProfile clean{CameraProfileOptions{}};
  EXPECT_TRUE(clean.clean());
  CameraMotion moving;
  moving.omega_camera_rad_s = {0, 2, 0};
  EXPECT_TRUE(identical(clean.apply(bgr, far_depth(), camera(), moving, 1), bgr));
}

TEST(CameraProfile, NoiseHasTheShotAndReadSigmaAndFollowsTheSeed) {
  CameraProfileOptions o = bare();
  o.electrons_per_dn = 50;
  o.read_noise_dn = 2;
  const CameraProfile p(o);
  const cv::Mat flat(240, 320, CV_8UC3, cv::Scalar::all(100));
  const cv::Mat a = p.apply(flat, far_depth(), camera(), {}, 7);
  cv::Scalar mean, sd;
  cv::meanStdDev(a.reshape(1), mean, sd);
  const double expected = std::sqrt(100.0 / 50 + 4.0);  // shot + read at unit gain
  EXPECT_NEAR(mean[0], 100.0, 0.1);
  EXPECT_NEAR(sd[0], expected, 0.05 * expected);
  EXPECT_TRUE(identical(a, p.apply(flat, far_depth(), camera(), {}, 7)));
  EXPECT_FALSE(identical(a, p.apply(flat, far_depth(), camera(), {}, 8)));
}

TEST(CameraProfile, AutomaticExposureMeetsItsTargetWithinItsGainsAndSaturates) {
  CameraProfileOptions o = bare();
  o.min_gain = 0.5;
  o.max_gain = 4;
  o.target_grey = 120;
  const CameraProfile p(o);
  EXPECT_DOUBLE_EQ(p.exposure_gain(60), 2.0);
  EXPECT_DOUBLE_EQ(p.exposure_gain(10), 4.0);   // dark: the largest gain
  EXPECT_DOUBLE_EQ(p.exposure_gain(250), 0.5);  // bright: the least
  // A dim forest with a bright gap: the gap clips when the gain lifts the rest.
  cv::Mat scene(240, 320, CV_8UC3, cv::Scalar::all(30));
  scene(cv::Rect(0, 0, 320, 24)).setTo(cv::Scalar::all(200));
  const cv::Mat out = p.apply(scene, far_depth(), camera(), {}, 1);
  EXPECT_EQ(out.at<cv::Vec3b>(5, 100), cv::Vec3b(255, 255, 255));
  EXPECT_NEAR(out.at<cv::Vec3b>(200, 100)[1], 30.0 * 120.0 / (0.9 * 30 + 0.1 * 200), 1.0);
}

TEST(CameraProfile, VignettingDarkensTheCornersByItsShare) {
  CameraProfileOptions o = bare();
  o.vignetting = 0.4;
  const CameraProfile p(o);
  const cv::Mat flat(240, 320, CV_8UC3, cv::Scalar::all(200));
  const cv::Mat out = p.apply(flat, far_depth(), camera(), {}, 1);
  EXPECT_NEAR(out.at<cv::Vec3b>(120, 160)[0], 200, 1);
  EXPECT_NEAR(out.at<cv::Vec3b>(0, 0)[0], 200 * 0.6, 2);
  EXPECT_NEAR(out.at<cv::Vec3b>(239, 319)[0], 200 * 0.6, 2);
  EXPECT_LT(out.at<cv::Vec3b>(120, 0)[0], out.at<cv::Vec3b>(120, 80)[0]);
}

// Columns of the middle row between dark and bright: 0 for a sharp edge.
int edge_width(const cv::Mat& bgr) {
  int n = 0;
  for (int u = 0; u < bgr.cols; ++u) {
    const int g = bgr.at<cv::Vec3b>(120, u)[1];
    n += g > 30 && g < 220;
  }
  return n;
}

TEST(CameraProfile, MotionBlursAlongTheImageMotion) {
  CameraProfileOptions o = bare();
  o.blur_samples = 8;
  o.exposure_s = 0.01;
  const CameraProfile p(o);
  cv::Mat edge(240, 320, CV_8UC3, cv::Scalar::all(10));
  edge(cv::Rect(160, 0, 160, 240)).setTo(cv::Scalar::all(240));
  EXPECT_EQ(edge_width(p.apply(edge, far_depth(), camera(), {}, 1)), 0);
  // Yaw at 2 rad/s: 0.02 rad in the exposure, about 4 px at fx = 208 px.
  CameraMotion yaw;
  yaw.omega_camera_rad_s = {0, 2, 0};
  const int yawed = edge_width(p.apply(edge, far_depth(), camera(), yaw, 1));
  EXPECT_GE(yawed, 3);
  EXPECT_LE(yawed, 6);
  // Sideways at 2 m/s: 2 cm in the exposure; at 1 m that is about 4 px, at infinity none.
  CameraMotion side;
  side.v_camera_m_s = {2, 0, 0};
  EXPECT_EQ(edge_width(p.apply(edge, far_depth(), camera(), side, 1)), 0);
  const cv::Mat near(240, 320, CV_32F, cv::Scalar(1.0f));
  const int shifted = edge_width(p.apply(edge, near, camera(), side, 1));
  EXPECT_GE(shifted, 3);
  EXPECT_LE(shifted, 6);
  // Blur needs the depth.
  EXPECT_THROW(p.apply(edge, cv::Mat(), camera(), side, 1), core::InputError);
}

TEST(CameraProfile, TheImageIsTheSameOnOneThreadAndOnTwo) {
  CameraProfileOptions o;
  o.profile = "realistic";  // blur, vignetting, exposure, noise and JPEG
  const CameraProfile p(o);
  cv::Mat bgr(240, 320, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::Mat depth(240, 320, CV_32F);
  cv::randu(depth, 0.5, 30.0);
  CameraMotion m;
  m.v_camera_m_s = {0.3, 0, 2};
  m.omega_camera_rad_s = {0.1, 0.8, 0};
  auto on = [&](int threads, std::uint64_t seed) {
    const core::OpenCvThreads scope(threads);
    return p.apply(bgr, depth, camera(), m, seed);
  };
  const cv::Mat one = on(1, 5), two = on(2, 5), other_seed = on(2, 6);
  EXPECT_TRUE(identical(one, two));
  EXPECT_FALSE(identical(one, other_seed));
}

TEST(CameraProfile, JpegKeepsTheImageCloseButNotExact) {
  CameraProfileOptions o = bare();
  o.jpeg_quality = 80;
  const CameraProfile p(o);
  cv::Mat bgr(240, 320, CV_8UC3);
  cv::randu(bgr, 60, 200);
  cv::GaussianBlur(bgr, bgr, cv::Size(7, 7), 2);
  const cv::Mat out = p.apply(bgr, far_depth(), camera(), {}, 1);
  EXPECT_FALSE(identical(out, bgr));
  EXPECT_LT(cv::norm(out, bgr, cv::NORM_L2) / std::sqrt(320.0 * 240 * 3), 4.0);
  // A camera used on board: the same without the compression (here: the input itself).
  const CameraProfile onboard(uncompressed(o));
  EXPECT_TRUE(identical(onboard.apply(bgr, far_depth(), camera(), {}, 1), bgr));
}

TEST(CameraProfile, CameraMotionIncludesTheLeverArm) {
  // Body yawing at 1 rad/s, camera 0.1 m ahead looking forward: it moves 0.1 m/s to the left
  // (camera x is right), and turns about its own y axis (down) by -1 rad/s.
  core::Pose T_body_camera = core::Pose::Identity();
  T_body_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera x right, y down, z forward
  T_body_camera.translation() = core::Vec3(0.1, 0, 0);
  const CameraMotion m =
      camera_motion(core::Pose::Identity(), core::Vec3::Zero(), core::Vec3(0, 0, 1), T_body_camera);
  EXPECT_NEAR(m.v_camera_m_s.x(), -0.1, 1e-12);
  EXPECT_NEAR(m.v_camera_m_s.norm(), 0.1, 1e-12);
  EXPECT_NEAR(m.omega_camera_rad_s.y(), -1.0, 1e-12);
}

TEST(CameraProfile, BadInputIsRefused) {
  const CameraProfile p(bare());
  EXPECT_THROW(p.apply(cv::Mat(240, 320, CV_8UC1), far_depth(), camera(), {}, 1), core::InputError);
  EXPECT_THROW(p.apply(cv::Mat(100, 100, CV_8UC3), far_depth(), camera(), {}, 1), core::InputError);
  CameraProfileOptions o = bare();
  o.profile = "fancy";
  EXPECT_ANY_THROW(CameraProfile{o});
  o = bare();
  o.max_gain = 0.8;  // below 1: out of range
  EXPECT_ANY_THROW(CameraProfile{o});
  core::ConfigSchema schema;
  CameraProfileOptions bound;
  describe(schema, "render.camera", bound);
  schema.set("render.camera.profile=realistic");
  EXPECT_EQ(bound.profile, "realistic");
  EXPECT_THROW(schema.set("render.camera.jpeg_quality=101"), core::ConfigError);
}

}  // namespace
}  // namespace thicket::render
