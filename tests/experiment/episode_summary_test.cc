// summary.json: the typed summary written and read back, the failure classes by their one
// name, old summaries without the avoided counts, and malformed ones refused.
#include "thicket/experiment/episode_summary.h"

#include <gtest/gtest.h>

#include "thicket/core/errors.h"

namespace thicket::experiment {
namespace {

using nlohmann::json;

EpisodeSummary example() {
  EpisodeSummary s;
  s.scenario = "whole-system";
  s.perception = "monocular";
  s.predictions = "multiple";
  s.pose = "flow";
  s.vehicle = "quadrotor";
  s.forest = "generated, one tree per 36 m^2";
  s.illumination = "winter";
  s.speed_m_s = 2.5;
  s.seed = 7;
  s.progress_m = 123.25;
  s.path_m = 140.5;
  s.heading_away_s = 2.5;
  s.longest_heading_away_s = 1.25;
  s.interventions_per_km = 24.34;
  s.time_s = 61.5;
  s.timed_out = true;
  s.crossings = 2;
  s.interventions = 3;
  s.mean_distance_between_interventions_m = 30.8125;
  s.trees_encountered = 40;
  s.trees_avoided = 37;
  s.large_trees_encountered = 10;
  s.large_trees_avoided = 9;
  s.small_trees_encountered = 30;
  s.small_trees_avoided = 28;
  s.trees_avoided_pct = 92.5;
  s.large_trees_avoided_pct = 90;
  s.small_trees_avoided_pct = 28.0 / 30 * 100;
  s.failures[sim::FailureKind::kThinTree] = 2;
  s.failures[sim::FailureKind::kNarrowFov] = 1;
  s.replan_ms_p50 = 1.5;
  s.replan_ms_p99 = 4.25;
  s.perception_ms_p50 = 20;
  s.perception_ms_p99 = 31;
  s.perception_rate_hz = 5;
  s.replan_rate_hz = 5;
  s.realtime_factor = 3.5;
  s.flow_pose = FlowPoseSummary{300, 0.875, 0.4};
  s.depth_groups = 6;
  return s;
}

TEST(EpisodeSummary, RoundTripThroughJson) {
  const EpisodeSummary s = example();
  const json j = to_json(s);
  const EpisodeSummary r = summary_from_json(json::parse(j.dump(2)), "test");
  EXPECT_EQ(to_json(r), j);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_TRUE(r.timed_out);
  EXPECT_DOUBLE_EQ(r.progress_m, 123.25);
  EXPECT_DOUBLE_EQ(r.path_m, 140.5);
  EXPECT_DOUBLE_EQ(r.longest_heading_away_s, 1.25);
  EXPECT_EQ(r.failures[sim::FailureKind::kThinTree], 2);
  EXPECT_EQ(r.failures.total(), 3);
  ASSERT_TRUE(r.flow_pose.has_value());
  EXPECT_EQ(r.flow_pose->frames, 300);
  EXPECT_DOUBLE_EQ(r.flow_pose->error_mean_m, 0.4);
  ASSERT_TRUE(r.depth_groups.has_value());
  EXPECT_EQ(*r.depth_groups, 6);
}

TEST(EpisodeSummary, FailureClassesAreNamedOnce) {
  const json j = to_json(example());
  ASSERT_EQ(j["failures"].size(), kFailureKinds.size());
  for (const auto k : kFailureKinds) EXPECT_TRUE(j["failures"].contains(sim::failure_name(k)));
  FailureCounts f;
  EXPECT_TRUE(f.add("foliage"));
  EXPECT_FALSE(f.add("no-such-class"));
  EXPECT_EQ(f[sim::FailureKind::kFoliage], 1);
  EXPECT_EQ(f.total(), 1);
}

TEST(EpisodeSummary, OptionalPartsAndOldSummaries) {
  EpisodeSummary s = example();
  s.flow_pose.reset();
  s.depth_groups.reset();
  const json j = to_json(s);
  EXPECT_FALSE(j.contains("flow_pose_frames"));
  EXPECT_FALSE(j.contains("depth_groups"));
  // A summary with only the percentages: the avoided counts recovered from them.
  const json old = {{"progress_m", 100.0},          {"interventions", 1},
                    {"trees_encountered", 20},      {"trees_avoided_pct", 95.0},
                    {"large_trees_encountered", 4}, {"large_trees_avoided_pct", 75.0}};
  const EpisodeSummary r = summary_from_json(old, "old");
  EXPECT_EQ(r.trees_avoided, 19);
  EXPECT_EQ(r.large_trees_avoided, 3);
  EXPECT_EQ(r.failures.total(), 0);
}

TEST(EpisodeSummary, MalformedSummariesAreRefused) {
  EXPECT_THROW(summary_from_json(json::array(), "x"), core::InputError);
  EXPECT_THROW(summary_from_json({{"interventions", 1}}, "x"), core::InputError);  // no distance
  EXPECT_THROW(summary_from_json({{"progress_m", "far"}, {"interventions", 1}}, "x"),
               core::InputError);
  EXPECT_THROW(summary_from_json({{"progress_m", 1.0}, {"interventions", 1}, {"failures", 3}}, "x"),
               core::InputError);
  EXPECT_THROW(read_summary("/no/such/summary.json"), core::InputError);
}

}  // namespace
}  // namespace thicket::experiment
