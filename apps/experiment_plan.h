// The plan of `thicket experiment`: conditions (episode specs) flown over several seeds, as in
// the experiments of Dey, Shankar, Zeng et al. (sec. "Experiments": high and low clutter,
// multiple against single predictions, over 1 km each). Format: docs/cli.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "episode.h"

namespace thicket::app {

// A configuration override of a plan: "key=value" (as for --set) and where it was written.
struct PlanSetting {
  std::string assignment;  // e.g. "sim.flight.timeout_s=600"
  std::string source;      // e.g. "config/experiments/paper.yml:12"
};

struct ExperimentCondition {
  std::string name;                   // folder name under runs/ ([A-Za-z0-9._-])
  std::string label;                  // for tables and plots ("": name)
  EpisodeSpec spec;                   // seed left at 1; distance and speed always set
  std::vector<PlanSetting> settings;  // the plan's, then the condition's own
};

struct ExperimentPlan {
  std::string path;  // the file read
  std::string name;
  std::string description;
  std::vector<std::uint64_t> seeds;
  std::vector<ExperimentCondition> conditions;
};

// Reads a plan file. Strict: an unknown key, a missing required key or a bad value is a
// core::InputError naming the file, the line and the key. Paths may use ${VAR} (the
// environment; THICKET_DATA_DIR defaults to the build's data folder) and are otherwise kept as
// written (relative to the working folder, as for `thicket fly`).
ExperimentPlan load_plan(const std::string& path);

// The external data folder: $THICKET_DATA_DIR, else the build's THICKET_DATA_DIR.
std::string data_dir();

}  // namespace thicket::app
