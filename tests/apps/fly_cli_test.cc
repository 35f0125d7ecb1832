// thicket fly end to end: a short known-obstacle flight, its outputs and its bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::run;

fs::path scratch(const std::string& name) { return cli::scratch_in("thicket_fly_cli_test", name); }

nlohmann::json summary(const fs::path& dir) { return cli::read_json(dir / "summary.json"); }

TEST(FlyCli, KnownObstaclesThroughAGeneratedForest) {
  const fs::path out = scratch("known"), again = scratch("again");
  const std::string args =
      "--quiet --seed 3 fly --perception known-obstacles --density 0.0278 "
      "--speed 2 --distance 150 --out ";
  ASSERT_EQ(run(args + out.string()).code, 0);
  ASSERT_EQ(run(args + again.string()).code, 0);
  for (const std::string f :
       {"summary.json", "trajectory.csv", "events.csv", "overhead.png", "snapshot.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto j = summary(out);
  for (const std::string key :
       {"progress_m", "path_m", "heading_away_s", "longest_heading_away_s", "interventions_per_km",
        "interventions", "mean_distance_between_interventions_m", "trees_encountered",
        "trees_avoided_pct", "large_trees_avoided_pct", "small_trees_avoided_pct", "replan_ms_p50",
        "replan_ms_p99"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GE(j["progress_m"].get<double>(), 150.0);
  EXPECT_FALSE(j["timed_out"].get<bool>());
  EXPECT_GT(j["trees_encountered"].get<int>(), 5);
  EXPECT_GE(j["trees_avoided_pct"].get<double>(), 95.0);
  // A seeded flight is repeatable.
  std::ifstream a(out / "trajectory.csv"), b(again / "trajectory.csv");
  const std::string ta((std::istreambuf_iterator<char>(a)), {});
  const std::string tb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ta, tb);
}

TEST(FlyCli, CrossesAStemMapAgainAndAgain) {
  const fs::path csv = fs::path(THICKET_DATA_DIR) / "stem-maps" / "longleaf.csv";
  if (!fs::exists(csv)) GTEST_SKIP() << "no external data at " << csv;
  const fs::path out = scratch("longleaf");
  const Outcome r =
      run("--quiet fly --stem-map " + csv.string() + " --distance 450 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = summary(out);
  EXPECT_GE(j["crossings"].get<int>(), 3);  // the plot is 200 m wide
  EXPECT_GT(j["trees_encountered"].get<int>(), 5);
}

TEST(FlyCli, BadInputExitsTwo) {
  const fs::path out = scratch("bad");
  const Outcome p = run("fly --perception radar --distance 10 --out " + out.string());
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.output.find("radar"), std::string::npos);
  EXPECT_EQ(run("fly --speed -3 --distance 10 --out " + out.string()).code, 2);
  EXPECT_EQ(run("fly --world /nonexistent.yml --distance 10 --out " + out.string()).code, 2);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
