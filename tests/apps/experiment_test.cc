// thicket experiment: the smoke plan end to end, resuming and --jobs giving the same results as
// an uninterrupted run, strict plan files, and the tables from hand-written summaries.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "experiment_compare.h"
#include "thicket/core/errors.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;
using cli::csv_without_timing;
using cli::without_timing;
using nlohmann::json;

const std::string kSmoke = std::string(THICKET_SOURCE_DIR) + "/config/experiments/smoke.yml";

fs::path scratch(const std::string& name) {
  return cli::scratch_in("thicket_experiment_test", name);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

json results(const fs::path& dir) { return json::parse(read(dir / "results.json")); }

TEST(ExperimentCli, SmokePlanEndToEnd) {
  const fs::path out = scratch("smoke");
  const cli::Outcome r = cli::run("experiment --plan " + kSmoke + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const std::string c : {"high", "low"}) {
    for (const std::string s : {"seed-1", "seed-2"}) {
      EXPECT_TRUE(fs::exists(out / "runs" / c / s / "summary.json")) << c << " " << s;
      EXPECT_TRUE(fs::exists(out / "runs" / c / s / "overhead.png")) << c << " " << s;
    }
    EXPECT_TRUE(fs::exists(out / "runs" / c / "condition.json"));
    EXPECT_TRUE(fs::exists(out / "runs" / c / "settings.yml"));
  }
  // One row per run, the summary's keys as columns.
  const std::string csv = read(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_EQ(csv.rfind("condition,seed,progress_m,path_m,", 0), 0u) << csv.substr(0, 200);
  for (const std::string col :
       {"interventions", "trees_avoided_pct", "failures.large_tree", "failures.narrow_fov",
        "failures.lost", "interventions_per_km", "realtime_factor"}) {
    EXPECT_NE(csv.find("," + col), std::string::npos) << col;
  }
  const json j = results(out);
  ASSERT_EQ(j["conditions"].size(), 2u);
  ASSERT_EQ(j["runs"].size(), 4u);
  for (const auto& c : j["conditions"]) {
    EXPECT_EQ(c["runs"], 2);
    EXPECT_GE(c["total_distance_m"].get<double>(), 40.0);
    const auto& m = c["mean_distance_between_interventions_m"];
    EXPECT_LE(m["lower"].get<double>(), m["estimate"].get<double>());
    const auto& t = c["trees_avoided_pct"];
    EXPECT_LE(t["lower"].get<double>(), t["upper"].get<double>());
    EXPECT_EQ(c["failures"].size(), 5u);
    const auto& per_km = c["interventions_per_km"];
    EXPECT_LE(per_km["lower"].get<double>(), per_km["estimate"].get<double>());
    EXPECT_LE(c["total_distance_m"].get<double>(), c["total_path_m"].get<double>() + 1e-6);
  }
  // The high-clutter condition meets more trees than the low one over the same distance.
  EXPECT_GT(j["conditions"][0]["trees_encountered"].get<int>(),
            j["conditions"][1]["trees_encountered"].get<int>());
  const std::string table = read(out / "table.md");
  for (const std::string row :
       {"High clutter", "Low clutter", "Progress toward the goal", "Path flown",
        "Interventions per km", "Large trees avoided", "Small trees avoided", "Overall accuracy",
        "Mean distance between interventions", "Failures: narrow FOV"}) {
    EXPECT_NE(table.find(row), std::string::npos) << row;
  }
  // Plots, unless this machine lacks python3 or matplotlib (then a warning, exit 0 as
  // checked above); a plot script that fails does not count as that.
  if (!cli::plots_unavailable_here(r.output)) {
    EXPECT_EQ(r.output.find("no plots:"), std::string::npos) << r.output;
    for (const std::string p : {"plot_distance_between_interventions.png", "plot_failures.png",
                                "plot_trees_avoided.png", "sheet_overheads.png"}) {
      EXPECT_TRUE(fs::exists(out / p)) << p << "\n" << r.output;
    }
  }
}

TEST(ExperimentCli, ResumingAndJobsGiveTheResultsOfOneUninterruptedRun) {
  const fs::path a = scratch("whole"), b = scratch("resumed");
  const std::string plan = "experiment --no-plots --plan " + kSmoke;
  ASSERT_EQ(cli::run(plan + " --jobs 2 --out " + a.string()).code, 0);
  ASSERT_EQ(cli::run(plan + " --jobs 1 --out " + b.string()).code, 0);
  EXPECT_EQ(without_timing(results(a)), without_timing(results(b)));
  EXPECT_EQ(csv_without_timing(a / "results.csv"), csv_without_timing(b / "results.csv"));

  // Interrupted: one run never finished, two left half-written (no summary.json; a file
  // still staged).
  fs::remove_all(b / "runs" / "low" / "seed-2");
  fs::remove(b / "runs" / "high" / "seed-1" / "summary.json");
  fs::rename(b / "runs" / "high" / "seed-2" / "overhead.png",
             b / "runs" / "high" / "seed-2" / ".overhead.png.tmp-1");  // killed while renaming
  const cli::Outcome r = cli::run(plan + " --jobs 2 --out " + b.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("3 runs to fly"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 done before"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(b / "runs" / "high" / "seed-2" / "overhead.png"));
  EXPECT_FALSE(fs::exists(b / "runs" / "high" / "seed-2" / ".overhead.png.tmp-1"));
  EXPECT_TRUE(fs::exists(b / "runs" / "low" / "seed-2" / "summary.json"));
  EXPECT_EQ(without_timing(results(a)), without_timing(results(b)));
  EXPECT_EQ(csv_without_timing(a / "results.csv"), csv_without_timing(b / "results.csv"));

  // Nothing left to fly: the same tables again.
  const cli::Outcome again = cli::run(plan + " --out " + b.string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("0 runs to fly"), std::string::npos) << again.output;
  EXPECT_EQ(without_timing(results(a)), without_timing(results(b)));

  // A settings.yml listing the same keys in another order, a section twice (as dumps did
  // before they grouped each section): the same configuration, still resumed.
  const fs::path settings = b / "runs" / "high" / "settings.yml";
  std::istringstream in(read(settings));
  std::string header, first_block, second_half, rest;
  int top_level = 0, children = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind('#', 0) == 0) {
      header += line + "\n";
      continue;
    }
    if (!line.empty() && line[0] != ' ') ++top_level;
    if (top_level == 1 && line.rfind("  ", 0) == 0 && line[2] != ' ') ++children;
    if (top_level > 1) {
      rest += line + "\n";
    } else if (children > 1 && children % 2 == 0) {
      second_half += line + "\n";  // every other direct child of the first section
    } else {
      first_block += line + "\n";
    }
  }
  ASSERT_GT(top_level, 2);
  ASSERT_FALSE(second_half.empty());
  const std::string name = first_block.substr(0, first_block.find('\n') + 1);
  write(settings, header + rest + first_block + name + second_half);
  const cli::Outcome reordered = cli::run(plan + " --out " + b.string());
  ASSERT_EQ(reordered.code, 0) << reordered.output;
  EXPECT_NE(reordered.output.find("0 runs to fly"), std::string::npos) << reordered.output;
}

TEST(ExperimentCli, AFolderFlownWithAnotherConditionIsNotResumed) {
  const fs::path out = scratch("changed"), plan = scratch("changed.yml");
  std::string text = read(kSmoke);
  write(plan, text);
  ASSERT_EQ(
      cli::run("experiment --no-plots --plan " + plan.string() + " --out " + out.string()).code, 0);
  const auto pos = text.find("0.0069444");
  ASSERT_NE(pos, std::string::npos);
  write(plan, text.replace(pos, 9, "0.0100000"));
  const cli::Outcome r =
      cli::run("experiment --no-plots --plan " + plan.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("was flown with another condition"), std::string::npos) << r.output;
  // A changed configuration (--set) is refused too.
  write(plan, read(kSmoke));
  const cli::Outcome s = cli::run(
      "--set sim.encounters.encounter_distance_m=1.5 experiment "
      "--no-plots --plan " +
      plan.string() + " --out " + out.string());
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_NE(s.output.find("encounter_distance_m"), std::string::npos) << s.output;
}

TEST(ExperimentCli, BadPlansExitTwoNamingTheKey) {
  const fs::path plan = scratch("bad.yml"), out = scratch("bad");
  const auto run_plan = [&](const std::string& text) {
    write(plan, text);
    return cli::run("experiment --no-plots --plan " + plan.string() + " --out " + out.string());
  };
  const std::string head =
      "name: bad\nsettings: {sim.flight.distance_m: 10}\nseeds: 1\nconditions:\n";
  cli::Outcome r = run_plan(head + "  - name: a\n    densty_per_m2: 0.02\n");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(plan.string() + ":6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("densty_per_m2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown key"), std::string::npos) << r.output;

  r = run_plan("speed: 2\n" + head + "  - name: a\n");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("speed"), std::string::npos) << r.output;

  r = run_plan(head + "  - name: a\n    settings:\n      sim.flight.no_such_key: 1\n");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sim.flight.no_such_key"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(plan.string() + ":7"), std::string::npos) << r.output;

  r = run_plan(head + "  - name: a\n    perception: sonar\n");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sonar"), std::string::npos) << r.output;

  r = run_plan(head + "  - name: a\n  - name: a\n");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("repeated"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "results.json"));

  r = cli::run("experiment --plan " + (out / "missing.yml").string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
}

// Every plan shipped in config/experiments resolves against today's keys (a key renamed or a
// value out of range in one of them exits 2 here), and lists one run per condition and seed.
// Run where out/model holds placeholders of the two models and THICKET_DATA_DIR one of the
// stem map (--list checks that they exist), so that it needs no external data.
TEST(ExperimentCli, EveryShippedPlanResolves) {
  const fs::path dir = scratch("shipped");
  write(dir / "out" / "model" / "depth.yml", "");
  write(dir / "out" / "model" / "depth_clean.yml", "");
  write(dir / "data" / "stem-maps" / "longleaf.csv", "x_m,y_m,dbh_m\n1,2,0.3\n10,-4,0.25\n");
  setenv("THICKET_DATA_DIR", (dir / "data").c_str(), 1);
  struct Unset {
    ~Unset() { unsetenv("THICKET_DATA_DIR"); }
  } unset;
  int plans = 0;
  for (const auto& e :
       fs::directory_iterator(fs::path(THICKET_SOURCE_DIR) / "config" / "experiments")) {
    if (e.path().extension() != ".yml") continue;
    ++plans;
    const cli::Outcome r = cli::run_in(dir, "experiment --plan " + e.path().string() + " --list");
    ASSERT_EQ(r.code, 0) << e.path() << "\n" << r.output;
    EXPECT_GE(std::count(r.output.begin(), r.output.end(), '\n'), 4) << e.path() << r.output;
  }
  EXPECT_GE(plans, 10);
}

TEST(ExperimentCli, WithoutMatplotlibTheTablesAreStillWritten) {
  const fs::path out = scratch("noplot");
  setenv("THICKET_PYTHON", "/nonexistent/python3", 1);
  const cli::Outcome r = cli::run("experiment --plan " + kSmoke + " --out " + out.string());
  unsetenv("THICKET_PYTHON");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: no plots: python3 not found"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "table.md"));
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  EXPECT_FALSE(fs::exists(out / "plot_failures.png"));
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
