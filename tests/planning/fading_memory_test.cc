// Fading memory: exponential decay and deletion times against the closed form, bounded
// capacity, and the voxel-grid radius queries against a linear scan.
#include "thicket/planning/fading_memory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace thicket::planning {
namespace {

TEST(FadingMemory, ScoreDecaysAndPointIsDeletedAtTheThreshold) {
  FadingMemoryOptions o;
  o.tau_s = 1.0;
  o.drop_below = 0.1;
  FadingMemory m(o);
  m.add({{1, 0, 0}, {2, 0, 0}}, 0.0);
  m.add({{3, 0, 0}}, 1.0);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(m.points()[0].score, std::exp(-1.0), 1e-12);
  EXPECT_NEAR(m.points()[2].score, 1.0, 1e-12);
  // Deleted once exp(-age / tau) < 0.1, i.e. at age tau ln 10 = 2.3026 s.
  m.update(2.30);
  EXPECT_EQ(m.size(), 3u);
  EXPECT_NEAR(m.points()[0].score, std::exp(-2.30), 1e-12);
  m.update(2.31);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.points()[0].p_local.x(), 3);
  m.update(3.30);
  EXPECT_EQ(m.size(), 1u);
  m.update(3.31);
  EXPECT_TRUE(m.empty());
  // The clock never runs backwards.
  m.update(1.0);
  EXPECT_EQ(m.now_s(), 3.31);
}

TEST(FadingMemory, WeightsAndStalePoints) {
  FadingMemoryOptions o;
  o.tau_s = 2.0;
  o.drop_below = 0.2;
  FadingMemory m(o);
  m.add({{0, 0, 0}}, 5.0, 0.5);  // lives until 2 ln(0.5 / 0.2) = 1.83 s old
  m.add({{0, 0, 0}}, 1.0);       // seen 4 s ago: exp(-2) = 0.135 < 0.2, never kept
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m.score_within({0, 0, 0}, 0.1), 0.5, 1e-6);
  m.update(5.0 + 1.82);
  EXPECT_EQ(m.size(), 1u);
  m.update(5.0 + 1.84);
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.score_within({0, 0, 0}, 1.0), 0.0);
}

TEST(FadingMemory, CapacityDropsTheOldest) {
  FadingMemoryOptions o;
  o.capacity = 5;
  FadingMemory m(o);
  for (int i = 0; i < 8; ++i) m.add({{double(i), 0, 0}}, 0.01 * i);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m.points().front().p_local.x(), 3);
  EXPECT_EQ(m.points().back().p_local.x(), 7);
}

void expect_matches_brute_force(const FadingMemory& m, std::mt19937_64& rng, double extent) {
  std::uniform_real_distribution<double> u(-0.1 * extent, 1.1 * extent), r(0.0, 0.1 * extent);
  for (int q = 0; q < 300; ++q) {
    const core::Vec3 p(u(rng), u(rng) - 0.5 * extent, u(rng) * 0.2);
    const double radius = r(rng);
    const auto fast = m.indices_within(p, radius);
    const auto slow = m.indices_within_brute_force(p, radius);
    ASSERT_EQ(fast, slow) << "query " << q;
    EXPECT_NEAR(m.score_within(p, radius), m.score_within_brute_force(p, radius),
                1e-5 * (1.0 + static_cast<double>(slow.size())));
  }
}

TEST(FadingMemory, RadiusQueryMatchesBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(0, 12), y(-6, 6), z(0, 3);
  FadingMemory m;
  for (int frame = 0; frame < 20; ++frame) {
    std::vector<core::Vec3> pts;
    for (int i = 0; i < 500; ++i) pts.emplace_back(x(rng), y(rng), z(rng));
    m.add(pts, 0.05 * frame);
  }
  ASSERT_EQ(m.size(), 10000u);
  expect_matches_brute_force(m, rng, 12.0);
  m.update(1.5);  // rescored: the index follows
  expect_matches_brute_force(m, rng, 12.0);
  // The grid's own query radius may exceed the whole cloud.
  EXPECT_EQ(m.indices_within({6, 0, 1}, 100.0).size(), m.size());
}

TEST(FadingMemory, SparseWideCloudMatchesBruteForce) {
  // Spread over 2 km: the grid coarsens its cells to stay small, answers stay exact.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> x(0, 2000), y(-1000, 1000), z(0, 400);
  std::vector<core::Vec3> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(x(rng), y(rng), z(rng));
  FadingMemory m;
  m.add(pts, 0.0);
  expect_matches_brute_force(m, rng, 2000.0);
}

}  // namespace
}  // namespace thicket::planning
