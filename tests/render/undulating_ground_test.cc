// The undulating-ground stepper against world::Ground::intersect (double, exact): every
// pixel it claims has the crossing within 1e-4 of the exact distance, every pixel it calls
// empty has none within the range, and eight pixels shaded at once are those shaded one by
// one, bit for bit.
#include "../../src/render/undulating_ground.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "thicket/render/illumination.h"

namespace thicket::render::detail {
namespace {

#if THICKET_UNDULATING_GROUND_AVX2

TEST(UndulatingGround, CrossingsAndShadingAgreeWithTheExactGround) {
  const world::Ground ground(world::GroundOptions{0.5, 30.0}, 11);
  const Illumination light = illumination_preset("summer");
  const GroundTexture texture = GroundTexture::procedural(light, 3, 256);
  const double range_m = 30;
  const Haze haze(light, range_m);
  const core::PinholeCamera cam{core::CameraOptions{}};
  const auto& K = cam.intrinsics();
  int hits = 0, empty = 0, unknown = 0, checked_views = 0;
  // Level, pitched down, rolled; near the origin and far from it (angles stay small).
  const core::Vec3 places[] = {{0, 0, 1.5}, {-3, 2, 2.5}, {4000, -2500, 1.2}};
  for (const core::Vec3& p : places) {
    for (double pitch : {0.0, 0.25, -0.05}) {
      core::Vec3 at = p;
      at.z() += ground.height(p.x(), p.y());
      const core::Pose T = core::pose_from_xyz_ypr(at, 0.4, pitch, 0.08) * cam.T_body_camera();
      if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "no AVX2";
      ASSERT_TRUE(UndulatingGround::usable(ground, K, T.translation()));
      UndulatingGround stepper(ground, texture, haze, light, K, T, range_m);
      ++checked_views;
      cv::Mat bgr8(1, K.width_px, CV_8UC3, cv::Scalar::all(0)), bgr1 = bgr8.clone();
      cv::Mat depth8(1, K.width_px, CV_32F, cv::Scalar(0)), depth1 = depth8.clone();
      cv::Mat cls8(1, K.width_px, CV_8U, cv::Scalar(0)), cls1 = cls8.clone();
      std::vector<int> missed(static_cast<std::size_t>(K.width_px));
      for (int v = 0; v < K.height_px; v += 3) {
        stepper.row(v);
        for (int u = 0; u < K.width_px; ++u) {
          const core::Vec3 d_c = cam.direction(core::Vec2(u + 0.5, v + 0.5));
          const core::Vec3 d = (T.linear() * d_c).normalized();
          const auto exact = ground.intersect(core::Ray{T.translation(), d}, range_m);
          float t = 0, gx = 0, gy = 0;
          if (stepper.ground(u, t, gx, gy)) {
            ++hits;
            ASSERT_TRUE(exact.has_value()) << "pixel " << u << ", " << v;
            EXPECT_NEAR(t, exact->t, 1e-4 * std::max(1.0, exact->t)) << u << ", " << v;
            const core::Vec3 n = core::Vec3(-gx, -gy, 1).normalized();
            EXPECT_GT(n.dot(exact->normal), 0.9999) << u << ", " << v;
          } else if (std::isinf(t)) {
            ++empty;
            EXPECT_FALSE(exact.has_value()) << "pixel " << u << ", " << v;
          } else {
            ++unknown;
          }
        }
        // A row at once (eight at a time where it can) against pixel by pixel.
        const int n = stepper.run(0, K.width_px, bgr8.ptr<cv::Vec3b>(), depth8.ptr<float>(),
                                  cls8.ptr<uchar>(), missed.data());
        int n1 = 0;
        for (int u = 0; u < K.width_px; ++u) {
          n1 += !stepper.shade(u, bgr1.ptr<cv::Vec3b>(), depth1.ptr<float>(), cls1.ptr<uchar>());
        }
        EXPECT_EQ(n, n1);
        EXPECT_EQ(cv::norm(bgr8, bgr1, cv::NORM_INF), 0) << "row " << v;
        EXPECT_EQ(cv::norm(depth8, depth1, cv::NORM_INF), 0) << "row " << v;
        EXPECT_EQ(cv::norm(cls8, cls1, cv::NORM_INF), 0) << "row " << v;
      }
    }
  }
  EXPECT_EQ(checked_views, 9);
  EXPECT_GT(hits, 30000);
  EXPECT_GT(empty, 20000);
  EXPECT_LT(unknown, (hits + empty) / 1000);  // the traced path is left a few
}

#endif

}  // namespace
}  // namespace thicket::render::detail
