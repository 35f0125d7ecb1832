#include "thicket/world/forest.h"

#include <gtest/gtest.h>

#include "thicket/core/random.h"
#include "thicket/world/world_file.h"

namespace thicket::world {
namespace {

Forest make_forest(double density, std::uint64_t seed, double undulation = 0.0) {
  WorldSpec spec;
  spec.seed = seed;
  spec.extent = {-30, -30, 30, 30};
  spec.ground.undulation_m = undulation;
  ForestGeneratorOptions g;
  g.density_per_m2 = density;
  spec.stems = ForestGenerator(g, seed).stems_in(spec.extent);
  return build_forest(spec);
}

TEST(Forest, IndexedRayCastEqualsBruteForce) {
  for (double undulation : {0.0, 0.4}) {
    const Forest f = make_forest(1.0 / 36, 11, undulation);
    ASSERT_GT(f.primitives().size(), 300u);
    core::Rng rng(5);
    std::uniform_real_distribution<double> pos(-35, 35), z(0.3, 12), dir(-1, 1);
    int obstacle_hits = 0;
    for (int i = 0; i < 3000; ++i) {
      core::Ray ray{Vec3(pos(rng), pos(rng), z(rng)),
                    Vec3(dir(rng), dir(rng), 0.4 * dir(rng)).normalized()};
      for (const RayFilter filter : {RayFilter{}, RayFilter{true, false}, RayFilter{false, true}}) {
        const auto a = f.ray_cast(ray, 60, filter);
        const auto b = f.ray_cast_brute(ray, 60, filter);
        ASSERT_EQ(a.has_value(), b.has_value()) << i;
        if (!a) continue;
        EXPECT_NEAR(a->distance_m, b->distance_m, 1e-9) << i;
        EXPECT_EQ(a->obstacle_id, b->obstacle_id) << i;
        EXPECT_EQ(a->kind, b->kind) << i;
        obstacle_hits += a->kind != ObstacleKind::kGround;
      }
    }
    EXPECT_GT(obstacle_hits, 1000);  // the comparison is not only of ground and sky
  }
}

TEST(Forest, NearestAndSphereCollisionEqualBruteForce) {
  const Forest f = make_forest(1.0 / 36, 12);
  core::Rng rng(6);
  std::uniform_real_distribution<double> pos(-30, 30), z(0.2, 6), r(0.1, 1.0);
  int collisions = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(pos(rng), pos(rng), z(rng));
    const auto brute = f.nearest_brute(p);
    const auto near = f.nearest(p, 10.0);
    if (brute.distance_m <= 10.0) {
      EXPECT_NEAR(near.distance_m, brute.distance_m, 1e-12);
      EXPECT_EQ(near.obstacle_id, brute.obstacle_id);
    } else {
      EXPECT_TRUE(std::isinf(near.distance_m));
    }
    const double radius = r(rng);
    const auto a = f.sphere_collision(p, radius);
    const auto b = f.sphere_collision_brute(p, radius);
    ASSERT_EQ(a.has_value(), b.has_value());
    EXPECT_EQ(a.has_value(), brute.distance_m < radius);
    if (a) {
      ++collisions;
      EXPECT_EQ(a->obstacle_id, b->obstacle_id);
      EXPECT_NEAR(a->penetration_m, radius - brute.distance_m, 1e-12);
    }
  }
  EXPECT_GT(collisions, 20);
}

TEST(Forest, CellHeightsDoNotRoundBelowThePrimitive) {
  // A sphere whose top is not a float: the cell must not be skipped (review case).
  Tree t;
  t.stem.id = 1;
  t.trunk = Cylinder{Vec3(40, 40, -0.3), Vec3(40, 40, 5), 0.2};
  t.foliage.push_back({Sphere{Vec3(3, 0, 18.652704568782354), 1.1291469400563585}, true});
  const Forest f({t}, Ground{});
  const core::Ray ray{Vec3(-10, 0, 19.781851308838714), Vec3(1, 0, 0)};
  const auto brute = f.ray_cast_brute(ray, 60);
  ASSERT_TRUE(brute);
  const auto indexed = f.ray_cast(ray, 60);
  ASSERT_TRUE(indexed);
  EXPECT_DOUBLE_EQ(indexed->distance_m, brute->distance_m);
}

TEST(Forest, KnownTrunkAnswersAnalytically) {
  Tree t;
  t.stem.id = 42;
  t.stem.xy_m = Vec2(10, 0);
  t.trunk = Cylinder{Vec3(10, 0, -0.3), Vec3(10, 0, 15), 0.25};
  const Forest f({t}, Ground{});
  const auto hit = f.ray_cast(core::Ray{Vec3(0, 0, 1.5), Vec3(1, 0, 0)}, 60);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 9.75, 1e-12);
  EXPECT_EQ(hit->obstacle_id, 42u);
  EXPECT_EQ(hit->kind, ObstacleKind::kTrunk);
  const auto ground = f.ray_cast(core::Ray{Vec3(0, 0, 1.5), Vec3(0, 0, -1)}, 60);
  ASSERT_TRUE(ground);
  EXPECT_EQ(ground->kind, ObstacleKind::kGround);
  EXPECT_NEAR(ground->distance_m, 1.5, 1e-12);
  EXPECT_NEAR(f.nearest(Vec3(7, 0, 2), 5).distance_m, 2.75, 1e-12);
  EXPECT_TRUE(f.sphere_collision(Vec3(9.5, 0, 2), 0.3));
  EXPECT_FALSE(f.sphere_collision(Vec3(9.4, 0, 2), 0.3));
}

}  // namespace
}  // namespace thicket::world
