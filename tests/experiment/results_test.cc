// The tables of an experiment from hand-written summaries, against counts worked out by hand.
#include "thicket/experiment/results.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "thicket/core/errors.h"
#include "thicket/experiment/statistics.h"

namespace thicket::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A comparison pairs the seeds both conditions flew and tests their counts exactly.
TEST(ExperimentResults, PairedComparisonOverTheSeedsBothFlew) {
  ExperimentPlan plan;
  plan.name = "t";
  plan.path = "t.yml";
  plan.seeds = {1, 2, 3};
  std::vector<ResolvedCondition> cs(2);
  cs[0].condition.name = "sys";
  cs[0].condition.label = "System";
  cs[1].condition.name = "blind";
  cs[1].condition.label = "Blind";
  cs[1].condition.spec.perception = PerceptionMode::kBlind;
  for (auto& c : cs) plan.conditions.push_back(c.condition);
  plan.comparisons = {{"sys", "blind"}};
  const auto run = [](const std::string& c, std::uint64_t seed, double d, int n) {
    return RunRecord{c, seed, "runs/" + c + "/seed-" + std::to_string(seed),
                     summary_from_json(json{{"progress_m", d}, {"interventions", n}}, c)};
  };
  // Seed 3 of the blind condition is missing: seeds 1 and 2 are paired.
  const std::vector<RunRecord> runs{run("sys", 1, 1000, 1), run("sys", 2, 1000, 1),
                                    run("sys", 3, 1000, 9), run("blind", 1, 1000, 12),
                                    run("blind", 2, 1000, 18)};
  const ExperimentTables t = make_tables(plan, cs, runs);
  const json& c = t.json["comparisons"][0];
  EXPECT_EQ(c["seeds"], json({1, 2}));
  EXPECT_EQ(c["interventions_a"], 2);
  EXPECT_EQ(c["interventions_b"], 30);
  EXPECT_DOUBLE_EQ(c["distance_a_m"].get<double>(), 2000.0);
  EXPECT_NEAR(c["interventions_per_km_b"]["estimate"].get<double>(), 15.0, 1e-12);
  EXPECT_NEAR(c["p_value"].get<double>(), conditional_binomial_p(2, 2000, 30, 2000), 1e-15);
  EXPECT_LT(c["p_value"].get<double>(), 1e-6);
  EXPECT_EQ(c["verdict"], "sys fewer");
  EXPECT_NE(t.markdown.find("| System | Blind | 2 | 1.00 ["), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("| sys fewer |"), std::string::npos) << t.markdown;
  // 1 against 2 is not decided.
  const std::vector<RunRecord> close{run("sys", 1, 1000, 1), run("blind", 1, 1000, 2)};
  EXPECT_EQ(make_tables(plan, cs, close).json["comparisons"][0]["verdict"], "undecided");
}

// A plan flying illuminations in turn: each one's interventions per km, in results.json and
// as rows of table.md.
TEST(ExperimentResults, InterventionsPerKmUnderEachIllumination) {
  ExperimentPlan plan;
  plan.name = "t";
  plan.path = "t.yml";
  plan.seeds = {1, 2, 3};
  plan.illuminations = {"summer", "low-sun"};
  ResolvedCondition c;
  c.condition.name = "sys";
  c.condition.label = "System";
  c.illuminations = plan.illuminations;
  plan.conditions.push_back(c.condition);
  const auto run = [](std::uint64_t seed, const char* light, double d, int n) {
    return RunRecord{
        "sys", seed, "runs/sys/seed-" + std::to_string(seed),
        summary_from_json(json{{"progress_m", d}, {"interventions", n}, {"illumination", light}},
                          "sys")};
  };
  const std::vector<RunRecord> runs{run(1, "summer", 500, 1), run(2, "low-sun", 250, 3),
                                    run(3, "summer", 500, 2)};
  const ExperimentTables t = make_tables(plan, {c}, runs);
  const json& by = t.json["conditions"][0]["by_illumination"];
  EXPECT_EQ(by["summer"]["interventions"], 3);
  EXPECT_DOUBLE_EQ(by["summer"]["distance_m"].get<double>(), 1000.0);
  EXPECT_NEAR(by["summer"]["interventions_per_km"]["estimate"].get<double>(), 3.0, 1e-12);
  EXPECT_NEAR(by["low-sun"]["interventions_per_km"]["estimate"].get<double>(), 12.0, 1e-12);
  EXPECT_EQ(t.json["plan"]["illuminations"], json({"summer", "low-sun"}));
  EXPECT_NE(t.markdown.find("| Interventions per km, low-sun | 12.00 ["), std::string::npos)
      << t.markdown;
  EXPECT_NE(t.markdown.find("illuminations in turn over the seeds: summer, low-sun"),
            std::string::npos)
      << t.markdown;
}

// The tables from hand-written summaries, against counts worked out by hand.
TEST(ExperimentResults, PooledCountsAndIntervals) {
  ExperimentPlan plan;
  plan.name = "t";
  plan.path = "t.yml";
  plan.seeds = {1, 2};
  ResolvedCondition c;
  c.condition.name = "a";
  c.condition.label = "A, multiple";
  c.settings.flight.distance_m = 500;
  plan.conditions = {c.condition};
  const auto summary = [](double d, int ints, int le, int la, int se, int sa, int large) {
    return json{{"progress_m", d},
                {"interventions", ints},
                {"trees_encountered", le + se},
                {"trees_avoided_pct", 100.0 * (la + sa) / (le + se)},  // counts recovered
                {"large_trees_encountered", le},
                {"large_trees_avoided_pct", 100.0 * la / le},
                {"small_trees_encountered", se},
                {"small_trees_avoided", sa},
                {"small_trees_avoided_pct", 100.0 * sa / se},
                {"failures", {{"large_tree", large}, {"foliage", ints - large}}},
                {"forest", "generated, density 0.03"},
                {"realtime_factor", 6.0}};
  };
  std::vector<RunRecord> runs{
      {"a", 1, "runs/a/seed-1", summary_from_json(summary(500, 3, 10, 9, 30, 28, 1), "1")},
      {"a", 2, "runs/a/seed-2", summary_from_json(summary(500, 2, 20, 18, 40, 39, 2), "2")}};
  const ExperimentTables t = make_tables(plan, {c}, runs);
  const json& a = t.json["conditions"][0];
  EXPECT_DOUBLE_EQ(a["total_distance_m"].get<double>(), 1000.0);
  EXPECT_EQ(a["interventions"], 5);
  // 1000 m / (5 + 1), Garwood for 5: [1.6235, 11.6683].
  EXPECT_NEAR(a["mean_distance_between_interventions_m"]["estimate"].get<double>(), 1000.0 / 6,
              1e-9);
  EXPECT_NEAR(a["mean_distance_between_interventions_m"]["lower"].get<double>(), 85.70, 0.01);
  EXPECT_NEAR(a["mean_distance_between_interventions_m"]["upper"].get<double>(), 615.96, 0.01);
  // Large: 27 of 30 pooled (Wilson [74.4, 96.5] %); small 67 of 70; all 94 of 100.
  EXPECT_EQ(a["large_trees_avoided"], 27);
  EXPECT_EQ(a["large_trees_encountered"], 30);
  EXPECT_NEAR(a["large_trees_avoided_pct"]["estimate"].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(a["large_trees_avoided_pct"]["lower"].get<double>(), 74.38, 0.01);
  EXPECT_NEAR(a["large_trees_avoided_pct"]["upper"].get<double>(), 96.54, 0.01);
  EXPECT_EQ(a["small_trees_avoided"], 67);
  EXPECT_EQ(a["trees_avoided"], 94);
  EXPECT_EQ(a["trees_encountered"], 100);
  EXPECT_EQ(a["failures"]["large_tree"], 3);
  EXPECT_EQ(a["failures"]["foliage"], 2);
  EXPECT_EQ(a["failures"]["narrow_fov"], 0);
  EXPECT_NEAR(a["failures_pct"]["large_tree"].get<double>(), 60.0, 1e-9);
  // Two runs with the same realtime factor: a zero-width t interval.
  EXPECT_DOUBLE_EQ(a["timing"]["realtime_factor"]["lower"].get<double>(), 6.0);
  // The CSV quotes a field holding a comma; the table shows the condition's label.
  EXPECT_NE(t.csv.find("\"generated, density 0.03\""), std::string::npos) << t.csv;
  EXPECT_NE(t.markdown.find("| A, multiple |"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("90.0 % [74.4, 96.5] (27/30)"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("167 m [86, 616] (5 interventions)"), std::string::npos) << t.markdown;
  EXPECT_NE(t.markdown.find("2 m/s, 500 m per run"), std::string::npos) << t.markdown;
}

}  // namespace
}  // namespace thicket::experiment
