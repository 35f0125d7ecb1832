// The plots of `thicket experiment`, drawn by scripts/plot_experiment.py (matplotlib) from
// results.json.
#pragma once

#include <filesystem>
#include <string>

namespace thicket::experiment {

struct PlotOutcome {
  bool drawn = false;
  std::string message;  // what was drawn, or why not (python3 or matplotlib missing, a failure)
};

// Runs the plotting script on `results_json`, writing beside it. The script is
// $THICKET_SCRIPTS_DIR/plot_experiment.py (default: the source tree's scripts/); the
// interpreter $THICKET_PYTHON, else the first of python3 and /usr/bin/python3 that has
// matplotlib. Never throws for a missing interpreter or library: the outcome says so.
PlotOutcome plot_experiment(const std::filesystem::path& results_json);

}  // namespace thicket::experiment
