#include "thicket/render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "thicket/core/errors.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/world/world_file.h"

namespace thicket::render {
namespace {

using core::Pose;
using core::Vec2;

world::Forest test_forest(std::uint64_t seed = 2, double undulation = 0) {
  world::WorldSpec spec;
  spec.seed = seed;
  spec.extent = {-40, -40, 40, 40};
  spec.ground.undulation_m = undulation;
  spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, seed).stems_in(spec.extent);
  return world::build_forest(spec);
}

core::CameraOptions down_options() {
  core::CameraOptions o;
  o.mount_pitch_deg = 90;
  return o;
}

PixelClass class_of(world::ObstacleKind k) {
  switch (k) {
    case world::ObstacleKind::kTrunk:
      return PixelClass::kTrunk;
    case world::ObstacleKind::kBranch:
      return PixelClass::kBranch;
    case world::ObstacleKind::kFoliage:
      return PixelClass::kFoliage;
    default:
      return PixelClass::kGround;
  }
}

// Every pixel's depth and class against a ray cast through the pixel centre.
void expect_matches_ray_cast(const world::Forest& forest, const Renderer& r,
                             const core::PinholeCamera& cam, const Pose& T_world_camera) {
  const Frame f = r.render(forest, cam, T_world_camera);
  const world::RayFilter filter{r.illumination().bare_trees, false};
  int obstacles = 0, sky = 0, mismatches = 0;
  for (int v = 0; v < cam.height(); ++v) {
    for (int u = 0; u < cam.width(); ++u) {
      const core::Vec3 d_c = cam.direction(Vec2(u + 0.5, v + 0.5));
      const core::Ray ray{T_world_camera.translation(),
                          (T_world_camera.linear() * d_c).normalized()};
      const auto hit = forest.ray_cast(ray, r.options().max_range_m, filter);
      const float depth = f.depth_m.at<float>(v, u);
      const auto cls = static_cast<PixelClass>(f.classes.at<uchar>(v, u));
      if (!hit) {
        mismatches += !(std::isinf(depth) && cls == PixelClass::kSky);
        ++sky;
        continue;
      }
      const double z = hit->distance_m / d_c.norm();
      mismatches += !(std::abs(depth - z) < 1e-4 * std::max(1.0, z) && cls == class_of(hit->kind));
      obstacles += hit->kind != world::ObstacleKind::kGround;
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(obstacles, 1000);  // the view holds trees, not only ground
  (void)sky;
}

TEST(Renderer, FrontDepthAndClassesEqualTheRayCast) {
  const auto forest = test_forest();
  const core::PinholeCamera cam{core::CameraOptions{}};
  for (const std::string preset : {"summer", "winter"}) {
    RenderOptions o;
    o.illumination = preset;
    const Renderer r(o);
    for (int i = 0; i < 4; ++i) {
      const Pose T =
          core::pose_from_xyz_ypr({-5.0 + 3 * i, 0.7 * i, 1.5}, 0.4 * i, 0.08 * (i - 1), 0.05 * i);
      expect_matches_ray_cast(forest, r, cam, T * cam.T_body_camera());
    }
  }
}

TEST(Renderer, BandsOnTwoThreadsGiveTheFrameOfOne) {
  const Renderer r{RenderOptions{}};
  const core::PinholeCamera front{core::CameraOptions{}}, down{down_options()};
  for (double undulation : {0.0, 0.4}) {
    const auto forest = test_forest(5, undulation);
    for (const auto* cam : {&front, &down}) {
      const Pose T =
          core::pose_from_xyz_ypr({-3.0, 1.0, 1.5}, 0.3, 0.05, 0.0) * cam->T_body_camera();
      Frame one, two;
      {
        const core::OpenCvThreads serial(0);
        one = r.render(forest, *cam, T);
      }
      {
        const core::OpenCvThreads parallel(2);
        two = r.render(forest, *cam, T);
      }
      EXPECT_EQ(cv::norm(one.bgr, two.bgr, cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(one.classes, two.classes, cv::NORM_INF), 0.0);
      cv::Mat same;
      cv::compare(one.depth_m, two.depth_m, same, cv::CMP_EQ);  // +inf sky equals itself
      EXPECT_EQ(cv::countNonZero(same), one.depth_m.rows * one.depth_m.cols);
    }
  }
}

world::Forest one_branch(const core::Vec3& a, const core::Vec3& b, double r) {
  world::Tree t;
  t.stem.id = 5;
  t.stem.xy_m = Vec2(30, 30);
  t.trunk = world::Cylinder{core::Vec3(30, 30, -0.3), core::Vec3(30, 30, 10), 0.2};
  t.branches.push_back(world::Cylinder{a, b, r});
  return world::Forest({t}, world::Ground{});
}

TEST(Renderer, BranchesAtTheLensAreNotCulled) {
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Renderer r{RenderOptions{}};
  const Pose T = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0) * cam.T_body_camera();
  const core::Vec3 c = T.translation();
  // Both ends below the near plane, the first end the higher one (review case).
  expect_matches_ray_cast(
      one_branch(c + core::Vec3(0.039, 0, -0.045), c + core::Vec3(-0.3, 0, -0.045), 0.03), r, cam,
      T);
  // A 3 mm branch across the view whose surface is 3 mm ahead of the lens.
  expect_matches_ray_cast(
      one_branch(c + core::Vec3(0.006, -1, 0), c + core::Vec3(0.006, 1, 0), 0.003), r, cam, T);
}

TEST(Renderer, CloseUpsEqualTheRayCast) {
  // Cameras within a metre of random primitives, looking anywhere: the culling near the lens
  // must not drop what the ray cast hits.
  const auto forest = test_forest(4);
  core::CameraOptions small;
  small.width_px = 80, small.height_px = 60;
  const core::PinholeCamera cam(small);
  const Renderer r{RenderOptions{}};
  core::Rng rng(17);
  std::uniform_real_distribution<double> off(-1, 1), angle(-3.14, 3.14), pitch(-1.5, 1.5);
  std::uniform_int_distribution<std::size_t> pick(0, forest.primitives().size() - 1);
  int mismatches = 0, obstacle_pixels = 0;
  for (int i = 0; i < 300; ++i) {
    const auto& p = forest.primitives()[pick(rng)];
    const core::Vec3 near =
        p.shape == world::Primitive::Shape::kSphere ? p.sphere.center : p.cylinder.a;
    core::Vec3 at = near + core::Vec3(off(rng), off(rng), 0.5 * off(rng));
    at.z() = std::clamp(at.z(), 0.3, 4.0);
    const Pose T = core::pose_from_xyz_ypr(at, angle(rng), pitch(rng), 0.3 * off(rng));
    const Frame f = r.render(forest, cam, T);
    for (int v = 0; v < 60; ++v) {
      for (int u = 0; u < 80; ++u) {
        const core::Vec3 d_c = cam.direction(Vec2(u + 0.5, v + 0.5));
        const auto hit = forest.ray_cast({T.translation(), (T.linear() * d_c).normalized()}, 60);
        const float depth = f.depth_m.at<float>(v, u);
        if (!hit) {
          mismatches += std::isfinite(depth);
          continue;
        }
        obstacle_pixels += hit->kind != world::ObstacleKind::kGround;
        mismatches += !(std::abs(depth - hit->distance_m / d_c.norm()) <
                        1e-4 * std::max(1.0, static_cast<double>(depth)));
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(obstacle_pixels, 100000);
}

TEST(Renderer, UndulatingGroundAndSteepPitchEqualTheRayCast) {
  const auto forest = test_forest(3, 0.4);
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Renderer r{RenderOptions{}};
  const Pose T = core::pose_from_xyz_ypr({0, 0, 2.0}, 0.3, core::deg_to_rad(35), 0);
  expect_matches_ray_cast(forest, r, cam, T * cam.T_body_camera());
}

TEST(Renderer, DownCameraSeesTheGroundAtItsHeight) {
  const auto forest = test_forest();
  const core::PinholeCamera cam{down_options()};
  const Renderer r{RenderOptions{}};
  // Find a spot with no tree part within 3 m.
  Pose T = Pose::Identity();
  for (double x = -20; x < 20; x += 0.5) {
    if (forest.nearest({x, 0, 1.0}, 3.0).distance_m > 3.0) {
      T = core::pose_from_xyz_ypr({x, 0, 1.5}, 0, 0, 0);
      break;
    }
  }
  const Frame f = r.render(forest, cam, T * cam.T_body_camera());
  EXPECT_NEAR(f.depth_m.at<float>(120, 160), 1.5f, 1e-5);  // this mount is at the body origin
  EXPECT_EQ(f.classes.at<uchar>(0, 0), static_cast<uchar>(PixelClass::kGround));
  cv::Mat grey;
  cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  EXPECT_GT(stddev[0], 5);  // textured, so that flow can be measured
}

TEST(Renderer, TracedAndSteppedGroundPixelsAgree) {
  // A sphere buried under the ground ahead is never seen (the ground hides it) but its image
  // covers the view of the ground, so those pixels take the traced path; without it the
  // stepped (SIMD) path shades them.
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Pose T =
      core::pose_from_xyz_ypr({0, 0, 1.5}, 0.3, core::deg_to_rad(30), 0.1) * cam.T_body_camera();
  world::Tree bush;
  bush.stem.id = 1;
  bush.trunk = world::Cylinder{core::Vec3(50, 50, 0), core::Vec3(50, 50, 1), 0.1};
  bush.foliage.push_back({world::Sphere{core::Vec3(8, 2, -40.2), 40}, false});
  const world::Forest with_bush({bush}, world::Ground{}), bare({}, world::Ground{});
  const Renderer r{RenderOptions{}};
  const Frame a = r.render(with_bush, cam, T), b = r.render(bare, cam, T);
  EXPECT_EQ(cv::countNonZero(a.classes != b.classes), 0);
  cv::Mat diff;
  cv::absdiff(a.bgr, b.bgr, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  EXPECT_LE(max_diff, 1);
  EXPECT_LE(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 1e-4);
}

TEST(Renderer, SameInputsGiveIdenticalImages) {
  const auto a = test_forest(8), b = test_forest(8);
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Renderer r{RenderOptions{}};
  const Pose T = core::pose_from_xyz_ypr({0, 0, 1.5}, 0.2, 0, 0) * cam.T_body_camera();
  const Frame fa = r.render(a, cam, T), fb = r.render(b, cam, T);
  EXPECT_EQ(cv::norm(fa.bgr, fb.bgr, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(fa.classes, fb.classes, cv::NORM_L1), 0);
  const Frame fc = r.render(test_forest(9), cam, T);
  EXPECT_GT(cv::norm(fa.bgr, fc.bgr, cv::NORM_L1), 0);
}

TEST(Renderer, TexturesAreFixedInTheWorld) {
  // A surface point seen from two nearby poses has (nearly) the same colour.
  const auto forest = test_forest();
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Renderer r{RenderOptions{}};
  const Pose T0 = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0) * cam.T_body_camera();
  const Pose T1 = core::pose_from_xyz_ypr({0.05, 0.02, 1.5}, 0.01, 0, 0) * cam.T_body_camera();
  const Frame f0 = r.render(forest, cam, T0), f1 = r.render(forest, cam, T1);
  double diff = 0, shuffled = 0;
  int n = 0;
  for (int v = 2; v < 238; v += 3) {
    for (int u = 2; u < 318; u += 3) {
      const float z = f0.depth_m.at<float>(v, u);
      if (!std::isfinite(z) || z > 15) continue;
      const auto p1 = cam.project(T1.inverse() * (T0 * cam.unproject({u + 0.5, v + 0.5}, z)));
      if (!p1 || !cam.in_image(*p1)) continue;
      const int u1 = static_cast<int>(p1->x()), v1 = static_cast<int>(p1->y());
      const float z1 = f1.depth_m.at<float>(v1, u1);
      if (std::abs(z1 - z) > 0.05 * z) continue;  // occluded or at an edge
      diff +=
          cv::norm(cv::Vec3d(f0.bgr.at<cv::Vec3b>(v, u)) - cv::Vec3d(f1.bgr.at<cv::Vec3b>(v1, u1)));
      shuffled += cv::norm(cv::Vec3d(f0.bgr.at<cv::Vec3b>(v, u)) -
                           cv::Vec3d(f1.bgr.at<cv::Vec3b>((v1 + 37) % 240, (u1 + 53) % 320)));
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  EXPECT_LT(diff / n, 0.35 * shuffled / n);
}

// appearance.vary: each forest its own palette, textures and haze, drawn from its seed; the
// geometry (depth, classes) is untouched, and without it every forest keeps the preset's.
TEST(Renderer, EachForestHasItsOwnAppearanceWhenAsked) {
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Pose T = core::pose_from_xyz_ypr({0, 0, 1.5}, 0.2, 0, 0) * cam.T_body_camera();
  RenderOptions varied;
  varied.appearance.vary = true;
  const Renderer plain{RenderOptions{}}, vary{varied};
  const auto forest = test_forest(8);
  const Frame p = plain.render(forest, cam, T), v = vary.render(forest, cam, T);
  EXPECT_EQ(cv::norm(p.depth_m, v.depth_m, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(p.classes, v.classes, cv::NORM_L1), 0);
  EXPECT_GT(cv::norm(p.bgr, v.bgr, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(v.bgr, vary.render(test_forest(8), cam, T).bgr, cv::NORM_L1), 0);
  // Over forests, the mean colour of each class spreads several times wider when varied.
  const auto spread = [&](const Renderer& r, PixelClass c) {
    double sum = 0, sum2 = 0;
    for (std::uint64_t seed = 20; seed < 30; ++seed) {
      const Frame f = r.render(test_forest(seed), cam, T);
      const double g = cv::mean(f.bgr, f.classes == static_cast<uchar>(c))[1];
      sum += g, sum2 += g * g;
    }
    return std::sqrt(std::max(0.0, sum2 / 10 - (sum / 10) * (sum / 10)));
  };
  for (const PixelClass c : {PixelClass::kTrunk, PixelClass::kFoliage, PixelClass::kGround}) {
    EXPECT_GT(spread(vary, c), 2.0 * spread(plain, c) + 2.0) << static_cast<int>(c);
  }
  const ForestAppearance none = draw_appearance(AppearanceOptions{}, 5);
  EXPECT_EQ(none.bark_tint, core::Vec3::Ones());
  EXPECT_EQ(none.haze_factor, 1.0);
  EXPECT_NE(draw_appearance(varied.appearance, 5).haze_factor,
            draw_appearance(varied.appearance, 6).haze_factor);
}

TEST(Renderer, WinterHidesCrownsAndSnowsTheGround) {
  const auto forest = test_forest();
  const core::PinholeCamera cam{core::CameraOptions{}};
  RenderOptions summer, winter;
  winter.illumination = "winter";
  const Pose T =
      core::pose_from_xyz_ypr({0, 0, 1.5}, 0, core::deg_to_rad(-20), 0) * cam.T_body_camera();
  const Frame s = Renderer(summer).render(forest, cam, T),
              w = Renderer(winter).render(forest, cam, T);
  auto count = [](const Frame& f, PixelClass c) {
    return cv::countNonZero(f.classes == static_cast<uchar>(c));
  };
  EXPECT_LT(count(w, PixelClass::kFoliage), count(s, PixelClass::kFoliage));
  EXPECT_GT(count(w, PixelClass::kSky), count(s, PixelClass::kSky));
  const cv::Mat ground = w.classes == static_cast<uchar>(PixelClass::kGround);
  EXPECT_GT(cv::mean(w.bgr, ground)[1], cv::mean(s.bgr, ground)[1] + 60);  // snow is bright
}

TEST(Renderer, StereoPairHasTheDisparityOfItsBaseline) {
  const auto forest = test_forest();
  const core::PinholeCamera cam{core::CameraOptions{}};
  const Renderer r{RenderOptions{}};
  const Pose T = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0) * cam.T_body_camera();
  const StereoFrame s = r.render_stereo(forest, cam, T);
  EXPECT_DOUBLE_EQ(s.baseline_m, 0.12);
  int checked = 0, eligible = 0;
  for (int v = 0; v < 240; v += 4) {
    for (int u = 60; u < 320; u += 4) {
      const float z = s.left.depth_m.at<float>(v, u);
      if (!std::isfinite(z) || z > 20) continue;
      const double d = cam.intrinsics().fx_px * 0.12 / z;  // expected disparity
      const int ur = static_cast<int>(std::lround(u - d));
      if (ur < 0) continue;
      ++eligible;
      const float zr = s.right.depth_m.at<float>(v, ur);
      if (std::abs(zr - z) < 0.02 * z) ++checked;
    }
  }
  ASSERT_GT(eligible, 1000);
  EXPECT_GT(checked, 0.8 * eligible);  // the rest are occlusion edges
}

TEST(Renderer, ExternalGroundImageIsUsed) {
  const auto path = std::filesystem::path(THICKET_DATA_DIR) / "aerial-forest/OSBS_029.png";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no external data at " << path;
  world::Forest empty({}, world::Ground{});
  const core::PinholeCamera cam{down_options()};
  RenderOptions o;
  o.ground_image = path.string();
  o.ground_image_gsd_m = 0.1;
  const Pose T = core::pose_from_xyz_ypr({3, -4, 10}, 0, 0, 0) * cam.T_body_camera();
  const Frame a = Renderer(o).render(empty, cam, T);
  const Frame b = Renderer(RenderOptions{}).render(empty, cam, T);
  EXPECT_GT(cv::norm(a.bgr, b.bgr, cv::NORM_L1) / static_cast<double>(a.bgr.total()), 20);
  o.ground_image = "/nonexistent.png";
  EXPECT_THROW(Renderer{o}, core::InputError);
}

TEST(Illumination, UnknownPresetIsAnInputError) {
  for (const auto& n : illumination_names()) EXPECT_EQ(illumination_preset(n).name, n);
  EXPECT_THROW(illumination_preset("autumn"), core::InputError);
}

}  // namespace
}  // namespace thicket::render
