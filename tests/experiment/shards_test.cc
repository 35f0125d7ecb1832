// Shards of a plan: every run in exactly one shard, the same assignment every time, costs
// balanced within the longest-processing-time bound, and the cost estimate ordered as the
// modes' measured speeds are.
#include "thicket/experiment/shards.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "thicket/core/errors.h"

namespace thicket::experiment {
namespace {

ResolvedCondition condition(PerceptionMode perception, PoseSource pose, double distance_m,
                            double speed_m_s = 2.0) {
  ResolvedCondition r;
  r.condition.spec.perception = perception;
  r.condition.spec.pose = pose;
  r.settings.flight.distance_m = distance_m;
  r.settings.stack.pursuit.max_speed_m_s = speed_m_s;
  return r;
}

std::vector<ResolvedCondition> mixed_plan() {
  return {condition(PerceptionMode::kMonocular, PoseSource::kFlow, 250),
          condition(PerceptionMode::kGroundtruthDepth, PoseSource::kFlow, 250),
          condition(PerceptionMode::kKnownObstacles, PoseSource::kGroundtruth, 1000),
          condition(PerceptionMode::kStereoDepth, PoseSource::kGroundtruth, 100, 1.0),
          condition(PerceptionMode::kMonocular, PoseSource::kGroundtruth, 500, 5.0)};
}

TEST(Shards, ParseShard) {
  const Shard s = parse_shard("3/8");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(parse_shard("0/1").count, 1);
  for (const std::string bad : {"8/8", "1", "/2", "1/", "-1/2", "0/0", "a/2", "1/2/3", " 1/2"}) {
    EXPECT_THROW(parse_shard(bad), core::InputError) << bad;
  }
  try {
    parse_shard("4/2", "--shard");
    ADD_FAILURE() << "4/2 was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--shard 4/2"), std::string::npos) << e.what();
  }
}

TEST(Shards, CostFollowsDistanceSpeedAndModes) {
  const auto cost = [](PerceptionMode p, PoseSource pose, double d, double v = 2.0) {
    return estimated_cost_s(condition(p, pose, d, v));
  };
  const auto G = PoseSource::kGroundtruth;
  EXPECT_LT(cost(PerceptionMode::kKnownObstacles, G, 250),
            cost(PerceptionMode::kGroundtruthDepth, G, 250));
  EXPECT_LT(cost(PerceptionMode::kGroundtruthDepth, G, 250),
            cost(PerceptionMode::kStereoDepth, G, 250));
  EXPECT_LT(cost(PerceptionMode::kStereoDepth, G, 250), cost(PerceptionMode::kMonocular, G, 250));
  EXPECT_LT(cost(PerceptionMode::kMonocular, G, 250),
            cost(PerceptionMode::kMonocular, PoseSource::kFlow, 250));
  // Twice the distance: twice the flying, the same setup.
  const CostModel m;
  const double one = cost(PerceptionMode::kMonocular, G, 250) - m.setup_s;
  EXPECT_NEAR(cost(PerceptionMode::kMonocular, G, 500) - m.setup_s, 2 * one, 1e-9);
  // Twice the speed: half the simulated time.
  EXPECT_NEAR(cost(PerceptionMode::kMonocular, G, 250, 4.0) - m.setup_s, one / 2, 1e-9);
}

TEST(Shards, EveryRunInExactlyOneShardTheSameEveryTime) {
  const auto plan = mixed_plan();
  const std::vector<std::uint64_t> seeds = {1, 2, 3, 5, 8, 13, 21};
  for (int n : {1, 2, 3, 7, 16, 100}) {
    const auto runs = plan_runs(plan, seeds, n);
    ASSERT_EQ(runs.size(), plan.size() * seeds.size());
    std::set<std::pair<std::size_t, std::uint64_t>> seen;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      EXPECT_EQ(runs[i].condition, i / seeds.size());  // plan order
      EXPECT_EQ(runs[i].seed, seeds[i % seeds.size()]);
      EXPECT_GE(runs[i].shard, 0);
      EXPECT_LT(runs[i].shard, n);
      seen.insert({runs[i].condition, runs[i].seed});
    }
    EXPECT_EQ(seen.size(), runs.size());
    const auto again = plan_runs(plan, seeds, n);
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(again[i].shard, runs[i].shard);
  }
}

TEST(Shards, LoadsAreBalancedWithinTheLongestFirstBound) {
  const auto plan = mixed_plan();
  std::vector<std::uint64_t> seeds(9);
  std::iota(seeds.begin(), seeds.end(), 1);
  for (int n : {2, 3, 4, 8}) {
    const auto runs = plan_runs(plan, seeds, n);
    std::vector<double> load(n, 0.0);
    double total = 0, longest_run = 0;
    for (const auto& r : runs) {
      load[r.shard] += r.cost_s;
      total += r.cost_s;
      longest_run = std::max(longest_run, r.cost_s);
    }
    // Graham: the longest shard is within the longest run of the mean (and 4/3 of optimal,
    // which is at least the mean and the longest run).
    const double longest = *std::max_element(load.begin(), load.end());
    EXPECT_LE(longest, total / n + longest_run + 1e-6) << n;
    EXPECT_LE(longest, 4.0 / 3.0 * std::max(total / n, longest_run) + 1e-6) << n;
    // Against a split by position (seed order), which leaves the costly conditions together.
    std::vector<double> naive(n, 0.0);
    for (std::size_t i = 0; i < runs.size(); ++i) naive[i * n / runs.size()] += runs[i].cost_s;
    EXPECT_LE(longest, *std::max_element(naive.begin(), naive.end()) + 1e-6) << n;
  }
}

TEST(Shards, EqualCostsAreSharedEvenlyButNotSeedBySeed) {
  const std::vector<ResolvedCondition> plan = {
      condition(PerceptionMode::kKnownObstacles, PoseSource::kGroundtruth, 20),
      condition(PerceptionMode::kKnownObstacles, PoseSource::kGroundtruth, 20)};
  const auto runs = plan_runs(plan, {1, 2}, 2);
  ASSERT_EQ(runs.size(), 4u);
  int on_first = 0;
  for (const auto& r : runs) on_first += r.shard == 0;
  EXPECT_EQ(on_first, 2);
  // 40 seeds of one condition in 4 shards, the plan's 4 illuminations in turn over the seeds
  // (seed mod 4): every shard gets 10 runs, and more than one illumination.
  std::vector<std::uint64_t> seeds(40);
  std::iota(seeds.begin(), seeds.end(), 1);
  const auto many = plan_runs({plan[0]}, seeds, 4);
  std::vector<int> count(4, 0);
  std::vector<std::set<std::uint64_t>> residues(4);
  for (const auto& r : many) {
    ++count[static_cast<std::size_t>(r.shard)];
    residues[static_cast<std::size_t>(r.shard)].insert(r.seed % 4);
  }
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(count[static_cast<std::size_t>(k)], 10) << k;
    EXPECT_GE(residues[static_cast<std::size_t>(k)].size(), 3u) << k;
  }
}

}  // namespace
}  // namespace thicket::experiment
