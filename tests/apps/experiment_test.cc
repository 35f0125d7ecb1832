// thicket experiment: the smoke plan end to end, resuming and --jobs giving the same results as
// an uninterrupted run, strict plan files, and the tables from hand-written summaries.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "experiment_plan.h"
#include "experiment_results.h"
#include "thicket/core/errors.h"

namespace thicket::app {
namespace {

namespace fs = std::filesystem;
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

// Wall-clock measures differ between any two runs; everything else must not.
bool is_timing(const std::string& key) {
  return key == "timing" || key == "realtime_factor" || key == "wall_s" ||
         key.find("_ms_p") != std::string::npos;
}

json without_timing(json j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!is_timing(it.key())) out[it.key()] = without_timing(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    for (auto& v : j) v = without_timing(v);
  }
  return j;
}

// The fields of one CSV line (quoted fields may hold commas; no field spans lines here).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  return fields;
}

// results.csv without its timing columns.
std::string csv_without_timing(const fs::path& p) {
  std::istringstream in(read(p));
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = csv_fields(line);
    if (keep.empty()) {
      for (const auto& f : fields) {
        const auto dot = f.rfind('.');
        keep.push_back(!is_timing(dot == std::string::npos ? f : f.substr(dot + 1)));
      }
    }
    EXPECT_EQ(fields.size(), keep.size()) << line;
    for (std::size_t i = 0; i < fields.size() && i < keep.size(); ++i) {
      if (keep[i]) out += fields[i] + ",";
    }
    out += "\n";
  }
  return out;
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
  EXPECT_EQ(csv.rfind("condition,seed,distance_m,", 0), 0u) << csv.substr(0, 200);
  for (const std::string col : {"interventions", "trees_avoided_pct", "failures.large_tree",
                                "failures.narrow_fov", "realtime_factor"}) {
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
    EXPECT_EQ(c["failures"].size(), 4u);
  }
  // The high-clutter condition meets more trees than the low one over the same distance.
  EXPECT_GT(j["conditions"][0]["trees_encountered"].get<int>(),
            j["conditions"][1]["trees_encountered"].get<int>());
  const std::string table = read(out / "table.md");
  for (const std::string row : {"High clutter", "Low clutter", "Total distance",
                                "Large trees avoided", "Small trees avoided", "Overall accuracy",
                                "Mean distance between interventions", "Failures: narrow FOV"}) {
    EXPECT_NE(table.find(row), std::string::npos) << row;
  }
  // Plots, unless this machine lacks matplotlib (then a warning, exit 0 as checked above).
  if (r.output.find("no plots:") == std::string::npos) {
    for (const std::string p : {"plot_distance_between_interventions.png", "plot_failures.png",
                                "plot_trees_avoided.png", "sheet_overheads.png"}) {
      EXPECT_TRUE(fs::exists(out / p)) << p << "\n" << r.output;
    }
  } else {
    EXPECT_NE(r.output.find("matplotlib"), std::string::npos) << r.output;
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
  const std::string head = "name: bad\ndistance_m: 10\nseeds: 1\nconditions:\n";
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

TEST(ExperimentPlan, SeedsDefaultsPathsAndSettings) {
  const fs::path plan = scratch("plan.yml");
  write(plan,
        "name: p\n"
        "distance_m: 100\n"
        "seeds: [4, 9]\n"
        "speed_m_s: 3\n"
        "settings:\n"
        "  sim:\n"
        "    encounters.large_dbh_m: 0.3\n"
        "defaults:\n"
        "  pose: flow\n"
        "  stem_map_path: ${THICKET_DATA_DIR}/stem-maps/longleaf.csv\n"
        "conditions:\n"
        "  - name: one\n"
        "    speed_m_s: 5\n"
        "    settings: {render.illumination: \"winter\"}\n"
        "  - name: two\n"
        "    label: Two\n"
        "    pose: groundtruth\n"
        "    distance_m: 50\n");
  const ExperimentPlan p = load_plan(plan.string());
  EXPECT_EQ(p.name, "p");
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{4, 9}));
  ASSERT_EQ(p.conditions.size(), 2u);
  const auto& one = p.conditions[0].spec;
  const auto& two = p.conditions[1].spec;
  EXPECT_EQ(one.pose, "flow");
  EXPECT_EQ(two.pose, "groundtruth");
  EXPECT_DOUBLE_EQ(one.speed_m_s, 5.0);
  EXPECT_DOUBLE_EQ(two.speed_m_s, 3.0);
  EXPECT_DOUBLE_EQ(one.distance_m, 100.0);
  EXPECT_DOUBLE_EQ(two.distance_m, 50.0);
  EXPECT_EQ(one.stem_map_path, data_dir() + "/stem-maps/longleaf.csv");
  EXPECT_EQ(p.conditions[0].label, "one");
  EXPECT_EQ(p.conditions[1].label, "Two");
  ASSERT_EQ(p.conditions[0].settings.size(), 2u);
  EXPECT_EQ(p.conditions[0].settings[0].assignment, "sim.encounters.large_dbh_m=0.3");
  EXPECT_EQ(p.conditions[0].settings[0].source, plan.string() + ":7");
  EXPECT_EQ(p.conditions[0].settings[1].assignment, "render.illumination=\"winter\"");
  EXPECT_EQ(p.conditions[1].settings.size(), 1u);

  write(plan, "name: p\ndistance_m: 100\nseeds: 3\nconditions:\n  - name: a\n");
  EXPECT_EQ(load_plan(plan.string()).seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  write(plan, "name: p\ndistance_m: 100\nseeds: 0\nconditions:\n  - name: a\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\ndistance_m: 100\nseeds: [1, 1]\nconditions:\n  - name: a\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\ndistance_m: -1\nseeds: 1\nconditions:\n  - name: a\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\ndistance_m: 1\nseeds: 1\nconditions:\n  - name: a/b\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan,
        "name: p\ndistance_m: 1\nseeds: 1\nconditions:\n  - {name: a, model_path: "
        "${NO_SUCH_VAR_X}}\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\nseeds: 1\nconditions:\n  - name: a\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);  // no distance_m
}

TEST(ExperimentPlan, ThePlansOfTheRepositoryLoad) {
  for (const std::string name : {"smoke", "paper", "longleaf", "speed", "clutter"}) {
    const std::string path =
        std::string(THICKET_SOURCE_DIR) + "/config/experiments/" + name + ".yml";
    ExperimentPlan p;
    ASSERT_NO_THROW(p = load_plan(path)) << path;
    double per_condition_m = 0;
    for (const auto& c : p.conditions) {
      per_condition_m = c.spec.distance_m * static_cast<double>(p.seeds.size());
      if (name == "paper" || name == "longleaf") {
        EXPECT_GE(per_condition_m, 1000.0) << c.name;
      }
      if (name != "speed") {
        EXPECT_DOUBLE_EQ(c.spec.speed_m_s, 2.0) << name << " " << c.name;
      }
    }
  }
}

// The tables from hand-written summaries, against counts worked out by hand.
TEST(ExperimentResults, PooledCountsAndIntervals) {
  ExperimentPlan plan;
  plan.name = "t";
  plan.path = "t.yml";
  plan.seeds = {1, 2};
  ExperimentCondition c;
  c.name = "a";
  c.label = "A, multiple";
  c.spec.distance_m = 500;
  plan.conditions = {c};
  const auto summary = [](double d, int ints, int le, int la, int se, int sa, int large) {
    return json{{"distance_m", d},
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
  std::vector<RunRecord> runs{{"a", 1, "runs/a/seed-1", summary(500, 3, 10, 9, 30, 28, 1)},
                              {"a", 2, "runs/a/seed-2", summary(500, 2, 20, 18, 40, 39, 2)}};
  const ExperimentTables t = make_tables(plan, runs);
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
}

}  // namespace
}  // namespace thicket::app
