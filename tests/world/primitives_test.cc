#include "thicket/world/primitives.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/random.h"
#include "thicket/world/ground.h"

namespace thicket::world {
namespace {

const Cylinder kTrunk{Vec3(5, 0, 0), Vec3(5, 0, 20), 0.5};

TEST(Cylinder, HorizontalRayHitsSideAtAnalyticDistance) {
  const Ray ray{Vec3(0, 0, 1.5), Vec3(1, 0, 0)};
  auto hit = intersect(ray, kTrunk, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.5, 1e-12);
  EXPECT_NEAR((hit->normal - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
}

TEST(Cylinder, OffsetAndObliqueRaysMatchTheCircleChord) {
  // Ray at lateral offset y0 hits where (x - 5)^2 + y0^2 = r^2.
  for (double y0 : {0.0, 0.2, 0.45, 0.499}) {
    const Ray ray{Vec3(0, y0, 1), Vec3(1, 0, 0)};
    auto hit = intersect(ray, kTrunk, 0, 100);
    ASSERT_TRUE(hit) << y0;
    EXPECT_NEAR(hit->t, 5 - std::sqrt(0.25 - y0 * y0), 1e-9);
  }
  EXPECT_FALSE(intersect(Ray{Vec3(0, 0.51, 1), Vec3(1, 0, 0)}, kTrunk, 0, 100));
  // Rising ray: same horizontal distance, longer along the ray.
  const Vec3 d = Vec3(1, 0, 1).normalized();
  auto hit = intersect(Ray{Vec3(0, 0, 1), d}, kTrunk, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.5 * std::sqrt(2.0), 1e-9);
}

TEST(Cylinder, CapsRangeAndInsideStart) {
  // From above, straight down onto the top cap.
  auto top = intersect(Ray{Vec3(5, 0.1, 30), Vec3(0, 0, -1)}, kTrunk, 0, 100);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->t, 10, 1e-12);
  EXPECT_NEAR(top->normal.z(), 1, 1e-12);
  // Above the top, a horizontal ray misses.
  EXPECT_FALSE(intersect(Ray{Vec3(0, 0, 21), Vec3(1, 0, 0)}, kTrunk, 0, 100));
  // Beyond t_max, no hit; from inside, no hit.
  EXPECT_FALSE(intersect(Ray{Vec3(0, 0, 1), Vec3(1, 0, 0)}, kTrunk, 0, 4.0));
  EXPECT_FALSE(intersect(Ray{Vec3(5, 0, 1), Vec3(1, 0, 0)}, kTrunk, 0, 100));
}

TEST(Cylinder, LeaningAxisIsHandled) {
  // A cylinder along x from (0,0,0) to (10,0,0), radius 1: a downward ray at x = 3.
  const Cylinder c{Vec3(0, 0, 0), Vec3(10, 0, 0), 1.0};
  auto hit = intersect(Ray{Vec3(3, 0, 5), Vec3(0, 0, -1)}, c, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4, 1e-12);
  EXPECT_NEAR(hit->normal.z(), 1, 1e-12);
}

TEST(SignedDistance, CylinderSideCapsAndEdges) {
  EXPECT_NEAR(signed_distance(Vec3(8, 0, 5), kTrunk), 2.5, 1e-12);
  EXPECT_NEAR(signed_distance(Vec3(5, 0, 5), kTrunk), -0.5, 1e-12);
  EXPECT_NEAR(signed_distance(Vec3(5, 0, 23), kTrunk), 3, 1e-12);
  EXPECT_NEAR(signed_distance(Vec3(8.5, 0, 24), kTrunk), 5, 1e-12);  // 3-4-5 past the rim
}

TEST(Sphere, RayAndDistance) {
  const Sphere s{Vec3(0, 0, 10), 2};
  auto hit = intersect(Ray{Vec3(0, 0, 0), Vec3(0, 0, 1)}, s, 0, 100);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 8, 1e-12);
  EXPECT_NEAR(hit->normal.z(), -1, 1e-12);
  EXPECT_NEAR(signed_distance(Vec3(3, 0, 14), s), 3, 1e-12);
  EXPECT_FALSE(intersect(Ray{Vec3(0, 0, 10), Vec3(0, 0, 1)}, s, 0, 100));
}

TEST(Ground, FlatPlaneMatchesAnalytic) {
  const Ground g;
  const Vec3 d = Vec3(1, 0, -0.5).normalized();
  auto hit = g.intersect(Ray{Vec3(0, 0, 1.5), d}, 100);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.5 / 0.5 * std::sqrt(1.25), 1e-9);
  EXPECT_FALSE(g.intersect(Ray{Vec3(0, 0, 1.5), Vec3(1, 0, 0)}, 100));
}

TEST(Ground, UndulatingHitsLieOnTheSurface) {
  GroundOptions o;
  o.undulation_m = 0.5;
  o.wavelength_m = 20;
  const Ground g(o, 3);
  core::Rng rng(1);
  std::uniform_real_distribution<double> a(-3, 3), e(-0.6, -0.02);
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec3 d = Vec3(std::cos(a(rng)), std::sin(a(rng)), e(rng)).normalized();
    auto hit = g.intersect(Ray{Vec3(0, 0, 1.5), d}, 500);
    if (!hit) continue;
    ++hits;
    const Vec3 p = Vec3(0, 0, 1.5) + hit->t * d;
    EXPECT_NEAR(p.z(), g.height(p.x(), p.y()), 1e-6);
    EXPECT_GT(hit->normal.z(), 0.9);
  }
  EXPECT_GT(hits, 150);
}

TEST(Ground, GrazingRaysFindTheFirstCrossing) {
  GroundOptions o;
  o.undulation_m = 1.5;
  o.wavelength_m = 30;
  const Ground g(o, 0);
  core::Rng rng(3);
  std::uniform_real_distribution<double> pos(-100, 100), az(-3.14, 3.14), el(-0.03, 0.0);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 origin(pos(rng), pos(rng), 1.8);
    if (origin.z() <= g.height(origin.x(), origin.y())) continue;
    const double a = az(rng), e = el(rng);
    const Vec3 d(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
    // Reference: a 1 cm march.
    double reference = -1;
    for (double t = 0; t < 150; t += 0.01) {
      const Vec3 p = origin + t * d;
      if (p.z() <= g.height(p.x(), p.y())) {
        reference = t;
        break;
      }
    }
    const auto hit = g.intersect(core::Ray{origin, d}, 150);
    ASSERT_EQ(hit.has_value(), reference >= 0) << i;
    if (hit) {
      ++hits;
      EXPECT_NEAR(hit->t, reference, 0.011) << i;
    }
  }
  EXPECT_GT(hits, 50);
}

TEST(Ground, LevelRayWithoutLimitTerminates) {
  // Review case: a level ray just under the band's top, with t_max = inf, that never meets
  // the surface used to march for ever; now the march ends (the test would time out).
  GroundOptions o;
  o.undulation_m = 0.5;
  const Ground g(o, 0);
  double highest = -1;  // along this line, over the first 2 km
  for (double x = 0; x < 2000; x += 0.05) highest = std::max(highest, g.height(x, 0));
  ASSERT_LT(highest, 0.499);
  EXPECT_FALSE(g.intersect(core::Ray{Vec3(0, 0, 0.499), Vec3(1, 0, 0)}, INFINITY).has_value());
}

}  // namespace
}  // namespace thicket::world
