// Plan files: strict keys, seeds, defaults, paths and settings; the repository's plans load.
#include "thicket/experiment/plan.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"

namespace thicket::experiment {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path p = test::scratch_dir() / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(ExperimentPlan, SeedsDefaultsPathsAndSettings) {
  const fs::path plan = scratch("plan.yml");
  write(plan,
        "name: p\n"
        "seeds: [4, 9]\n"
        "settings:\n"
        "  sim:\n"
        "    encounters.large_dbh_m: 0.3\n"
        "  sim.flight.distance_m: 100\n"
        "defaults:\n"
        "  pose: flow\n"
        "  stem_map_path: ${THICKET_DATA_DIR}/stem-maps/longleaf.csv\n"
        "conditions:\n"
        "  - name: one\n"
        "    perception: monocular\n"
        "    settings: {render.illumination: \"winter\", control.pursuit.max_speed_m_s: 5}\n"
        "  - name: two\n"
        "    label: Two\n"
        "    pose: groundtruth\n"
        "    scenario: rover-stereo\n");
  const ExperimentPlan p = load_plan(plan.string());
  EXPECT_EQ(p.name, "p");
  EXPECT_EQ(p.seeds, (std::vector<std::uint64_t>{4, 9}));
  ASSERT_EQ(p.conditions.size(), 2u);
  const auto& one = p.conditions[0].spec;
  const auto& two = p.conditions[1].spec;
  EXPECT_EQ(one.pose, PoseSource::kFlow);
  EXPECT_EQ(one.perception, PerceptionMode::kMonocular);
  EXPECT_EQ(one.predictions, Predictions::kDefault);
  EXPECT_EQ(two.pose, PoseSource::kGroundtruth);
  EXPECT_EQ(two.scenario, Scenario::kRoverStereo);
  EXPECT_EQ(one.stem_map_path, data_dir() + "/stem-maps/longleaf.csv");
  EXPECT_EQ(p.conditions[0].label, "one");
  EXPECT_EQ(p.conditions[1].label, "Two");
  ASSERT_EQ(p.conditions[0].settings.size(), 4u);
  EXPECT_EQ(p.conditions[0].settings[0].assignment, "sim.encounters.large_dbh_m=0.3");
  EXPECT_EQ(p.conditions[0].settings[0].source, plan.string() + ":5");
  EXPECT_EQ(p.conditions[0].settings[1].assignment, "sim.flight.distance_m=100");
  EXPECT_EQ(p.conditions[0].settings[2].assignment, "render.illumination=\"winter\"");
  EXPECT_EQ(p.conditions[0].settings[3].assignment, "control.pursuit.max_speed_m_s=5");
  EXPECT_EQ(p.conditions[1].settings.size(), 2u);

  write(plan, "name: p\nseeds: 3\nconditions:\n  - name: a\n");
  EXPECT_EQ(load_plan(plan.string()).seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  write(plan, "name: p\nseeds: 0\nconditions:\n  - name: a\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\nseeds: [1, 1]\nconditions:\n  - name: a\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\nseeds: 1\nconditions:\n  - name: a/b\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan,
        "name: p\nseeds: 1\nconditions:\n  - {name: a, model_path: "
        "${NO_SUCH_VAR_X}}\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  // The numbers are settings now: the old condition keys are unknown.
  write(plan, "name: p\nseeds: 1\nconditions:\n  - {name: a, speed_m_s: 3}\n");
  EXPECT_THROW(load_plan(plan.string()), core::InputError);
  write(plan, "name: p\nseeds: 1\nconditions:\n  - {name: a, perception: sonar}\n");
  try {
    load_plan(plan.string());
    ADD_FAILURE() << "an unknown perception mode was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plan.yml:4: perception sonar: expected one of"),
              std::string::npos)
        << e.what();
  }
}

TEST(ExperimentPlan, ComparisonsNameTwoConditionsOfThePlan) {
  const fs::path plan = scratch("cmp") / "plan.yml";
  const std::string head =
      "name: p\nseeds: 2\nconditions:\n  - {name: sys, perception: groundtruth-depth}\n"
      "  - {name: floor, perception: blind}\n";
  write(plan, head + "comparisons:\n  - {a: sys, b: floor}\n");
  const ExperimentPlan p = load_plan(plan.string());
  ASSERT_EQ(p.comparisons.size(), 1u);
  EXPECT_EQ(p.comparisons[0].a, "sys");
  EXPECT_EQ(p.comparisons[0].b, "floor");
  EXPECT_EQ(p.conditions[1].spec.perception, PerceptionMode::kBlind);
  const auto refused = [&](const std::string& cmp, const std::string& message) {
    write(plan, head + "comparisons:\n" + cmp);
    try {
      load_plan(plan.string());
      ADD_FAILURE() << "accepted: " << cmp;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  refused("  - {a: sys, b: ceiling}\n", "plan.yml:7: b: ceiling is not a condition of the plan");
  refused("  - {a: sys, b: sys}\n", "a condition compared with itself");
  refused("  - {a: sys}\n", "b: missing");
  refused("  - {a: sys, b: floor, c: x}\n", "c: unknown key in a comparison");
}

// Every condition is checked before anything is flown: its settings against the schema, its
// modes against each other and the files it needs.
TEST(ExperimentPlan, ResolvingChecksEveryConditionFirst) {
  const fs::path plan = scratch("resolve.yml");
  write(plan,
        "name: p\nseeds: 1\n"
        "settings: {sim.flight.distance_m: 30}\n"
        "conditions:\n"
        "  - {name: a, settings: {control.pursuit.max_speed_m_s: 3}}\n"
        "  - {name: b, settings: {world.generator.density_per_m2: 0.01}}\n");
  const Settings base;
  auto resolved = resolve_plan(load_plan(plan.string()), base, {"sim.flight.distance_m=40"});
  ASSERT_EQ(resolved.size(), 2u);
  EXPECT_DOUBLE_EQ(resolved[0].settings.stack.pursuit.max_speed_m_s, 3.0);
  EXPECT_DOUBLE_EQ(resolved[1].settings.stack.pursuit.max_speed_m_s,
                   base.stack.pursuit.max_speed_m_s);
  EXPECT_DOUBLE_EQ(resolved[1].settings.generator.density_per_m2, 0.01);
  EXPECT_DOUBLE_EQ(resolved[0].settings.flight.distance_m, 40.0);  // the command line wins
  EXPECT_EQ(resolved[0].condition.spec.predictions, Predictions::kSingle);
  EXPECT_NE(resolved[0].settings_yaml.find("max_speed_m_s: 3"), std::string::npos);

  const auto fails = [&](const std::string& condition, const std::string& expected) {
    write(plan, "name: p\nseeds: 1\nconditions:\n  - " + condition + "\n");
    try {
      resolve_plan(load_plan(plan.string()), base, {});
      ADD_FAILURE() << condition << " was resolved";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  fails("{name: a, settings: {control.pursuit.max_sped_m_s: 3}}", "max_sped_m_s");
  fails("{name: a, settings: {control.pursuit.max_speed_m_s: 12}}", "max_speed_m_s");
  fails("{name: a, perception: known-obstacles, predictions: multiple}",
        "--predictions multiple needs --perception monocular");
  fails("{name: a, stem_map_path: /no/such/map.csv}", "stem_map_path /no/such/map.csv not found");
  fails("{name: a, perception: monocular, model_path: /no/such/model.yml}",
        "model_path /no/such/model.yml not found");
}

// Seeds read exactly; a key twice in one settings mapping, an over-long name and a label that
// would break table.md are refused, naming the file and line.
TEST(ExperimentPlan, SeedsNamesLabelsAndSettingsAreReadStrictly) {
  const fs::path plan = scratch("strict.yml");
  const auto error_of = [&](const std::string& text) {
    write(plan, text);
    try {
      load_plan(plan.string());
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  write(plan,
        "name: p\nseeds: [9007199254740993, 18446744073709551615, 0]\n"
        "conditions:\n  - {name: a}\n");
  EXPECT_EQ(load_plan(plan.string()).seeds,
            (std::vector<std::uint64_t>{9007199254740993ull, 18446744073709551615ull, 0}));
  EXPECT_NE(error_of("name: p\nseeds: [1.0]\nconditions:\n  - {name: a}\n").find("seeds"),
            std::string::npos);
  EXPECT_NE(error_of("name: p\nseeds: 1e2\nconditions:\n  - {name: a}\n").find("whole number"),
            std::string::npos);
  EXPECT_NE(error_of("name: p\nseeds: 1\nsettings: {sim.flight.distance_m: 5, sim.flight: "
                     "{distance_m: 6}}\nconditions:\n  - {name: a}\n")
                .find("sim.flight.distance_m: given twice"),
            std::string::npos);
  EXPECT_NE(error_of("name: p\nseeds: 1\nconditions:\n  - {name: " + std::string(101, 'a') + "}\n")
                .find("at most 100"),
            std::string::npos);
  EXPECT_NE(error_of("name: p\nseeds: 1\nconditions:\n  - {name: a, label: 'x | y'}\n")
                .find("without '|'"),
            std::string::npos);
  // A condition's settings may override the defaults' (not twice in one mapping).
  EXPECT_EQ(error_of("name: p\nseeds: 1\ndefaults: {settings: {sim.flight.distance_m: 5}}\n"
                     "conditions:\n  - {name: a, settings: {sim.flight.distance_m: 6}}\n"),
            "");
}

TEST(ExperimentPlan, IlluminationsAreFlownInTurnOverTheSeeds) {
  const fs::path plan = scratch("lights.yml");
  const std::string head = "name: p\nseeds: 5\n";
  write(plan, head + "illuminations: [winter, low-sun]\nconditions:\n  - {name: a}\n");
  const ExperimentPlan p = load_plan(plan.string());
  EXPECT_EQ(p.illuminations, (std::vector<std::string>{"winter", "low-sun"}));
  const auto resolved = resolve_plan(p, Settings{}, {});
  ASSERT_EQ(resolved.size(), 1u);
  EXPECT_EQ(resolved[0].settings_of(1).render.illumination, "winter");
  EXPECT_EQ(resolved[0].settings_of(2).render.illumination, "low-sun");
  EXPECT_EQ(resolved[0].settings_of(5).render.illumination, "winter");
  EXPECT_EQ(resolved[0].settings_of(0).render.illumination, "low-sun");  // (0 - 1) mod 2
  EXPECT_DOUBLE_EQ(resolved[0].settings_of(2).flight.distance_m,
                   resolved[0].settings.flight.distance_m);  // nothing else changes
  // --set render.illumination would be recorded in settings.yml and flown by no seed.
  try {
    resolve_plan(p, Settings{}, {"render.illumination=low-sun"});
    ADD_FAILURE() << "--set render.illumination was taken with the plan's illuminations";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("illuminations set render.illumination per seed"),
              std::string::npos)
        << e.what();
  }
  const auto refused = [&](const std::string& text, const std::string& message) {
    write(plan, head + text);
    try {
      load_plan(plan.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  refused("illuminations: [summer, dusk]\nconditions:\n  - {name: a}\n",
          "lights.yml:3: illuminations: 'dusk' is not one of summer|");
  refused("illuminations: []\nconditions:\n  - {name: a}\n", "expected a list");
  refused(
      "illuminations: [summer]\nconditions:\n"
      "  - {name: a, settings: {render.illumination: winter}}\n",
      "lights.yml:5: render.illumination: the plan's illuminations set it per seed");
}

TEST(ExperimentPlan, ThePlansOfTheRepositoryLoad) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(std::string(THICKET_SOURCE_DIR) +
                                                           "/config/experiments")) {
    if (e.path().extension() == ".yml") names.push_back(e.path().stem().string());
  }
  EXPECT_GE(names.size(), 13u);  // every plan of the folder, the new ones too
  for (const std::string& name : names) {
    const std::string path =
        std::string(THICKET_SOURCE_DIR) + "/config/experiments/" + name + ".yml";
    ExperimentPlan p;
    ASSERT_NO_THROW(p = load_plan(path)) << path;
    // The settings are checked as resolve_plan does, without the files of the data folder.
    for (auto& c : p.conditions) {
      c.spec.stem_map_path.clear();
      c.spec.perception = PerceptionMode::kKnownObstacles;
      c.spec.predictions = Predictions::kDefault;
    }
    std::vector<ResolvedCondition> resolved;
    ASSERT_NO_THROW(resolved = resolve_plan(p, Settings{}, {})) << path;
    for (const auto& r : resolved) {
      const double per_condition_m =
          r.settings.flight.distance_m * static_cast<double>(p.seeds.size());
      if (name == "paper" || name == "paper-realistic" || name == "longleaf") {
        EXPECT_GE(per_condition_m, 1000.0) << r.condition.name;
      }
      if (name != "speed") {
        EXPECT_DOUBLE_EQ(r.settings.stack.pursuit.max_speed_m_s, 2.0)
            << name << " " << r.condition.name;
      }
    }
  }
}

}  // namespace
}  // namespace thicket::experiment
