#include "thicket/core/camera.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/random.h"

namespace thicket::core {
namespace {

TEST(Camera, IntrinsicsFromFieldOfView) {
  const auto k = intrinsics_from_fov(320, 240, 75);
  EXPECT_NEAR(k.fx_px, 160 / std::tan(deg_to_rad(37.5)), 1e-9);
  EXPECT_DOUBLE_EQ(k.cx_px, 160);
  EXPECT_DOUBLE_EQ(k.cy_px, 120);
}

TEST(Camera, ProjectUnprojectRoundTrip) {
  const PinholeCamera cam(CameraOptions{});
  Rng rng(4);
  std::uniform_real_distribution<double> u(0, 320), v(0, 240), z(0.2, 80);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 uv(u(rng), v(rng));
    const double depth = z(rng);
    const Vec3 p = cam.unproject(uv, depth);
    EXPECT_NEAR(p.z(), depth, 1e-12);
    const auto back = cam.project(p);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR((*back - uv).norm(), 0, 1e-9);
  }
  EXPECT_FALSE(cam.project(Vec3(0, 0, -1)).has_value());
}

TEST(Camera, FrontMountLooksForwardWithImageUpAlongBodyUp) {
  const PinholeCamera cam(CameraOptions{});
  const Pose T_camera_body = cam.T_body_camera().inverse();
  const auto centre = cam.project(T_camera_body * Vec3(5, 0, 0));
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 160, 1e-9);
  EXPECT_NEAR(centre->y(), 120, 1e-9);
  const auto left = cam.project(T_camera_body * Vec3(5, 1, 0));   // body left -> image left
  const auto above = cam.project(T_camera_body * Vec3(5, 0, 1));  // body up -> image up
  EXPECT_LT(left->x(), 160);
  EXPECT_LT(above->y(), 120);
}

TEST(Camera, DownMountLooksDownWithImageTopForward) {
  CameraOptions o;
  o.mount_pitch_deg = 90;
  const PinholeCamera cam(o);
  const Pose T_camera_body = cam.T_body_camera().inverse();
  const auto below = cam.project(T_camera_body * Vec3(0, 0, -2));
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->x(), 160, 1e-9);
  EXPECT_NEAR(below->y(), 120, 1e-9);
  const auto ahead = cam.project(T_camera_body * Vec3(0.5, 0, -2));
  EXPECT_LT(ahead->y(), 120);
}

TEST(Geometry, PositivePitchTiltsTheNoseDown) {
  const Mat3 R = rotation_from_ypr(0, deg_to_rad(10), 0);
  EXPECT_LT((R * Vec3::UnitX()).z(), 0);
  const Mat3 Y = rotation_from_ypr(deg_to_rad(90), 0, 0);
  EXPECT_NEAR((Y * Vec3::UnitX() - Vec3::UnitY()).norm(), 0, 1e-12);  // yaw left
}

}  // namespace
}  // namespace thicket::core
