// The plan of `thicket experiment`: conditions (episode modes plus settings) flown over several
// seeds, as in
// the experiments of Dey, Shankar, Zeng et al. (sec. "Experiments": high and low clutter,
// multiple against single predictions, over 1 km each). Format: docs/cli.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thicket/experiment/episode.h"

namespace thicket::experiment {

// A configuration override of a plan: "key=value" (as for --set) and where it was written.
struct PlanSetting {
  std::string assignment;  // e.g. "sim.flight.timeout_s=600"
  std::string source;      // e.g. "config/experiments/paper.yml:12"
};

struct ExperimentCondition {
  std::string name;                   // folder name under runs/ ([A-Za-z0-9._-])
  std::string label;                  // for tables and plots ("": name)
  EpisodeSpec spec;                   // modes and paths; seed left at 1
  std::vector<PlanSetting> settings;  // the plan's, then the condition's own (speed, distance...)
};

// Two conditions whose interventions table.md compares, paired over the seeds both flew.
struct PlanComparison {
  std::string a, b;  // condition names
};

struct ExperimentPlan {
  std::string path;  // the file read
  std::string name;
  std::string description;
  std::vector<std::uint64_t> seeds;
  // The illuminations flown in turn: seed s under [(s - 1) % size], in every condition, so
  // that each illumination has the same seeds everywhere (empty: render.illumination).
  std::vector<std::string> illuminations;
  std::vector<ExperimentCondition> conditions;
  std::vector<PlanComparison> comparisons;
};

// Reads a plan file. Strict: an unknown key, a missing required key or a bad value is a
// core::InputError naming the file, the line and the key. Paths may use ${VAR} (the
// environment; THICKET_DATA_DIR defaults to the build's data folder) and are otherwise kept as
// written (relative to the working folder, as for `thicket fly`).
ExperimentPlan load_plan(const std::string& path);

// One condition made concrete: its settings (the command's, then the plan's overrides, then
// the command line's --set again so that it wins) and its resolved spec.
struct ResolvedCondition {
  ExperimentCondition condition;  // spec resolved (resolve_spec)
  Settings settings;              // validated
  std::string settings_yaml;      // the whole resolved configuration, to detect a changed one
  std::vector<std::string> illuminations;  // the plan's (ExperimentPlan::illuminations)

  // The settings of the run of `seed`: `settings` under that seed's illumination.
  Settings settings_of(std::uint64_t seed) const;
};

// Every condition of `plan` resolved and checked before anything is flown: settings keys and
// rules, mode combinations and the files a run would stop on. core::InputError naming the
// plan, the condition and the key or file.
std::vector<ResolvedCondition> resolve_plan(const ExperimentPlan& plan, const Settings& base,
                                            const std::vector<std::string>& sets);

// The external data folder: $THICKET_DATA_DIR, else the build's THICKET_DATA_DIR.
std::string data_dir();

}  // namespace thicket::experiment
