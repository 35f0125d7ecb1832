// Depth maps to local-frame points: the projection round trip through the camera model and
// the pose, per pixel and per patch, and the values that are left out.
#include "thicket/planning/points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "thicket/core/errors.h"

namespace thicket::planning {
namespace {

core::PinholeCamera front_camera() {
  core::CameraOptions c;
  c.mount_xyz_m = {0.1, 0.0, 0.0};
  return core::PinholeCamera(c);
}

TEST(ProjectToPoints, PerPixelRoundTrip) {
  const core::PinholeCamera cam = front_camera();
  const core::Pose T_local_body = core::pose_from_xyz_ypr({3, -2, 1.5}, 0.7, 0.05, -0.02);
  cv::Mat depth(cam.height(), cam.width(), CV_32F);
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) depth.at<float>(r, c) = 1.0f + 0.01f * float(r + c);
  }
  const std::vector<core::Vec3> pts = project_to_points(depth, cam, T_local_body);
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(cam.width() * cam.height()));
  const core::Pose T_camera_local = (T_local_body * cam.T_body_camera()).inverse();
  for (std::size_t i = 0; i < pts.size(); i += 997) {
    const int r = static_cast<int>(i) / cam.width(), c = static_cast<int>(i) % cam.width();
    const core::Vec3 p_camera = T_camera_local * pts[i];
    EXPECT_NEAR(p_camera.z(), depth.at<float>(r, c), 1e-9);  // depth is z, not range
    const auto uv = cam.project(p_camera);
    ASSERT_TRUE(uv.has_value());
    EXPECT_NEAR(uv->x(), c + 0.5, 1e-6);
    EXPECT_NEAR(uv->y(), r + 0.5, 1e-6);
  }
}

TEST(ProjectToPoints, PerPatchUsesPatchCentres) {
  const core::PinholeCamera cam = front_camera();   // 320x240
  cv::Mat depth(15, 20, CV_32F, cv::Scalar(4.0f));  // 16 px patches
  const std::vector<core::Vec3> pts = project_to_points(depth, cam, core::Pose::Identity());
  ASSERT_EQ(pts.size(), 300u);
  // The patch at row 7, col 10 is centred at pixel (168, 120): just right of the axis.
  const core::Vec3 p_body = pts[7 * 20 + 10];
  const core::Vec3 want = cam.T_body_camera() * cam.unproject({168, 120}, 4.0);
  EXPECT_NEAR((p_body - want).norm(), 0, 1e-12);
  EXPECT_NEAR(p_body.x(), 4.1, 1e-12);  // forward, from the camera 0.1 m ahead of the body
  EXPECT_LT(p_body.y(), 0);             // right of centre is body -y
}

TEST(ProjectToPoints, LeavesOutInvalidSkyAndBeyondRange) {
  const core::PinholeCamera cam = front_camera();
  cv::Mat depth(15, 20, CV_32F, cv::Scalar(5.0f));
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(0, 1) = std::numeric_limits<float>::infinity();
  depth.at<float>(0, 2) = -std::numeric_limits<float>::infinity();
  depth.at<float>(0, 3) = 0.0f;
  depth.at<float>(0, 4) = -1.0f;
  depth.at<float>(0, 5) = 20.0f;  // at max_range_m: saturated
  depth.at<float>(0, 6) = 35.0f;
  depth.at<float>(0, 7) = 0.05f;  // below min_range_m
  depth.at<float>(0, 8) = 19.9f;  // kept
  ProjectionOptions o;
  o.max_range_m = 20;
  EXPECT_EQ(project_to_points(depth, cam, core::Pose::Identity(), o).size(), 300u - 8u);
}

TEST(ProjectToPoints, StrideAndBadSizes) {
  const core::PinholeCamera cam = front_camera();
  ProjectionOptions o;
  o.stride_px = 4;
  cv::Mat full(240, 320, CV_32F, cv::Scalar(3.0f));
  EXPECT_EQ(project_to_points(full, cam, core::Pose::Identity(), o).size(), 80u * 60u);
  EXPECT_THROW(
      project_to_points(cv::Mat(7, 9, CV_32F, cv::Scalar(1.0f)), cam, core::Pose::Identity()),
      core::InputError);
  EXPECT_THROW(
      project_to_points(cv::Mat(15, 20, CV_64F, cv::Scalar(1.0)), cam, core::Pose::Identity()),
      core::InputError);
}

}  // namespace
}  // namespace thicket::planning
