// thicket fly end to end: a short known-obstacle flight, its outputs and its bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "experiment_compare.h"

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

// A plot of one tree: every crossing starts head-on to it (the plot has no width), and the
// run-up is long enough to plan around it (with a run-up of 3 m it was hit every time).
TEST(FlyCli, ALoneTreeAtThePlotsEdgeIsAvoidedOnEveryCrossing) {
  const fs::path csv = scratch("one.csv"), out = scratch("one");
  std::ofstream(csv) << "x_m,y_m,dbh_m\n5,0,0.3\n";
  const Outcome r =
      run("--quiet fly --stem-map " + csv.string() + " --distance 60 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = summary(out);
  EXPECT_GE(j["crossings"].get<int>(), 3);
  EXPECT_EQ(j["trees_encountered"].get<int>(), 1);
  EXPECT_EQ(j["interventions"].get<int>(), 0);
}

// A stem map in UTM coordinates flies as the same map near the origin: the renderer's
// floats keep their precision (at a northing of 3.4e6 m a float steps by 0.25 m). Positions
// in eighths of a metre, so that the far map moves back exactly.
TEST(FlyCli, AStemMapFarFromTheOriginFliesAsNearIt) {
  const fs::path near_csv = scratch("near.csv"), far_csv = scratch("far.csv");
  {
    std::ofstream n(near_csv), f(far_csv);
    n << "x_m,y_m,dbh_m\n";
    f << "x_m,y_m,dbh_m\n";
    for (int i = 0; i < 40; ++i) {
      const double x = 0.125 * ((i * 37) % 320), y = 0.125 * ((i * 53) % 160), dbh = 0.2;
      n << x << "," << y << "," << dbh << "\n";
      f << std::fixed << 500000 + x << "," << 3400000 + y << "," << dbh << "\n";
    }
  }
  const fs::path a = scratch("near"), b = scratch("far");
  const std::string fly = "fly --pose flow --distance 30 --stem-map ";
  const Outcome near = run(fly + near_csv.string() + " --out " + a.string());
  ASSERT_EQ(near.code, 0) << near.output;
  const Outcome far = run(fly + far_csv.string() + " --out " + b.string());
  ASSERT_EQ(far.code, 0) << far.output;
  EXPECT_NE(far.output.find("moved by (-500000, -3400000) m near the origin"), std::string::npos)
      << far.output;
  EXPECT_EQ(near.output.find("near the origin"), std::string::npos) << near.output;
  EXPECT_EQ(cli::read_text(a / "trajectory.csv"), cli::read_text(b / "trajectory.csv"));
  EXPECT_NE(summary(b)["forest"].get<std::string>().find("moved by -500000, -3400000 m"),
            std::string::npos);
}

// So does a point cloud of virtual obstacles in UTM coordinates (doubles: a float PLY at
// 3.4e6 m would itself step by 0.25 m).
TEST(FlyCli, APointCloudFarFromTheOriginFliesAsNearIt) {
  const fs::path near_ply = scratch("near.ply"), far_ply = scratch("far.ply");
  {
    std::ofstream n(near_ply), f(far_ply);
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 60\nproperty double x\nproperty double y\n"
        "property double z\nend_header\n";
    n << head;
    f << head;
    for (int i = 0; i < 60; ++i) {
      const double x = 3 + 0.125 * ((i * 37) % 160), y = 0.125 * ((i * 53) % 40);
      const double z = 0.25 * (1 + i % 6);
      n << x << " " << y << " " << z << "\n";
      f << std::fixed << 500000 + x << " " << 3400000 + y << " " << z << "\n";
    }
  }
  const fs::path a = scratch("near-cloud"), b = scratch("far-cloud");
  const std::string fly =
      "fly --scenario uav-hardware-in-the-loop --distance 30 --virtual-obstacles ";
  const Outcome near = run(fly + near_ply.string() + " --out " + a.string());
  ASSERT_EQ(near.code, 0) << near.output;
  const Outcome far = run(fly + far_ply.string() + " --out " + b.string());
  ASSERT_EQ(far.code, 0) << far.output;
  EXPECT_NE(far.output.find("moved by (-500000, -3400000) m near the origin"), std::string::npos)
      << far.output;
  EXPECT_EQ(near.output.find("near the origin"), std::string::npos) << near.output;
  EXPECT_EQ(cli::read_text(a / "trajectory.csv"), cli::read_text(b / "trajectory.csv"));
  EXPECT_GT(summary(a)["trees_encountered"].get<int>(), 0);
  EXPECT_NE(summary(b)["forest"].get<std::string>().find("moved by -500000, -3400000 m"),
            std::string::npos);
  // Elevations instead of heights above the ground: every obstacle would be far overhead.
  const fs::path high_ply = scratch("high.ply");
  std::ofstream(high_ply) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n5 0 312.5\n6 1 314\n";
  const Outcome high = run(fly + high_ply.string() + " --out " + scratch("high").string());
  EXPECT_EQ(high.code, 2);
  EXPECT_NE(high.output.find("lowest point is at z = 312.5 m"), std::string::npos) << high.output;
}

TEST(FlyCli, BadInputExitsTwo) {
  const fs::path out = scratch("bad");
  const Outcome p = run("fly --perception radar --distance 10 --out " + out.string());
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.output.find("radar"), std::string::npos);
  EXPECT_EQ(run("fly --speed -3 --distance 10 --out " + out.string()).code, 2);
  EXPECT_EQ(run("fly --world /nonexistent.yml --distance 10 --out " + out.string()).code, 2);
  // Options that the forest given would ignore are refused, not dropped.
  const std::string csv = scratch("plot.csv").string();
  std::ofstream(csv) << "x_m,y_m,dbh_m\n5,0,0.3\n";
  const Outcome d = run("fly --stem-map " + csv + " --density 0.1 --out " + out.string());
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.output.find("--stem-map excludes --density"), std::string::npos) << d.output;
  const Outcome v = run("fly --scenario uav-hardware-in-the-loop --virtual-obstacles " + csv +
                        " --stem-map " + csv + " --out " + out.string());
  EXPECT_EQ(v.code, 2);
  EXPECT_NE(v.output.find("--virtual-obstacles excludes --stem-map"), std::string::npos)
      << v.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
