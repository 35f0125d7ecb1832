// thicket features time | select (thicket/experiment/feature_budget.h): runs them and prints
// their tables.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/experiment/feature_budget.h"

namespace thicket::app {
namespace fs = std::filesystem;

void cmd_features_time(const Settings& s, const Common& c, const std::string& data, int frames,
                       int repeats) {
  const fs::path out = c.out.empty() ? fs::path(data) / "costs.json" : fs::path(c.out);
  const auto t = experiment::time_feature_groups(s, data, frames, repeats, out, !c.quiet);
  std::ostringstream table;
  table << std::left << std::setw(18) << "group" << std::right << std::setw(6) << "dims"
        << std::setw(12) << "median ms" << std::setw(10) << "min ms" << std::setw(10) << "max ms"
        << std::setw(12) << "wall ms"
        << "\n";
  for (const auto& g : t.groups) {
    table << std::left << std::setw(18) << g.name << std::right << std::setw(6) << g.dims
          << std::setw(12) << fmt(g.median_ms, 2) << std::setw(10) << fmt(g.min_ms, 2)
          << std::setw(10) << fmt(g.max_ms, 2) << std::setw(12) << fmt(g.wall_median_ms, 2) << "\n";
  }
  table << std::left << std::setw(18) << "all" << std::right << std::setw(6) << "" << std::setw(12)
        << fmt(t.total_ms, 2) << "\n";
  if (!c.quiet) std::cout << table.str();
  say(c, "wrote " + out.string() + " (median of " + std::to_string(t.frames * t.repeats) +
             " runs per group, one thread, thread CPU time)");
}

void cmd_features_select(const Settings& s, const Common& c, const std::string& data,
                         const std::string& method, const std::string& costs) {
  if (c.out.empty()) throw core::InputError("features select needs --out DIR");
  refuse_output_over_inputs(c.out, {{"--data", data}, {"--costs", costs}});
  const auto r = experiment::select_feature_groups(s, data, method, costs, c.out,
                                                   [&](const std::string& l) { say(c, l); });
  std::ostringstream table;
  table << std::left << std::setw(4) << "k" << std::setw(18) << "group" << std::right
        << std::setw(10) << "ms" << std::setw(10) << "cum ms" << std::setw(10) << "expl var"
        << std::setw(14) << "held-out m"
        << "\n";
  table << std::left << std::setw(4) << "0" << std::setw(18) << "(none)" << std::right
        << std::setw(10) << "" << std::setw(10) << fmt(0, 2) << std::setw(10) << fmt(0.0)
        << std::setw(14) << fmt(r.constant_heldout_rmse_m) << "\n";
  for (std::size_t k = 0; k < r.steps.size(); ++k) {
    const auto& step = r.steps[k];
    table << std::left << std::setw(4) << k + 1 << std::setw(18) << step.name << std::right
          << std::setw(10) << fmt(step.cost_ms, 2) << std::setw(10) << fmt(step.cumulative_ms, 2)
          << std::setw(10) << fmt(step.explained_variance) << std::setw(14)
          << fmt(r.heldout_rmse_m[k]) << "\n";
  }
  if (!c.quiet) std::cout << table.str();
  say(c, "lowest near-optimality ratio over " + std::to_string(r.budgets) +
             " budgets: " + fmt(r.min_optimality_ratio));
  say(c, "wrote " + c.out + "/{sequence.json,optimality.json,sequence.png,prefix_*.yml}");
}

}  // namespace thicket::app
