// The tables of `thicket experiment`: one row per run and, per condition, the measures of
// Dey, Shankar, Zeng et al. (sec. "Experiments", their table and results figure) with 95 %
// confidence intervals (thicket/sim/experiment_stats.h).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiment_plan.h"

namespace thicket::app {

struct RunRecord {
  std::string condition;  // the condition's name
  std::uint64_t seed = 0;
  std::string dir;         // relative to the experiment folder: runs/<condition>/seed-<n>
  nlohmann::json summary;  // the run's summary.json
};

// The failure types of summary.json's `failures`, in the paper's order.
const std::vector<std::string>& failure_types();

// Pooled counts and intervals of one condition's runs (see docs/cli.md, results.json).
// Wall-time measures (realtime factor, replan times) are kept apart under "timing".
nlohmann::json aggregate_condition(const ExperimentCondition& c,
                                   const std::vector<RunRecord>& runs);

struct ExperimentTables {
  std::string csv;       // results.csv: condition, seed, then every summary key (flattened)
  nlohmann::json json;   // results.json: the plan, per-condition aggregates and every run
  std::string markdown;  // table.md: conditions side by side
};
// `runs` in plan order (conditions, then seeds).
ExperimentTables make_tables(const ExperimentPlan& plan, const std::vector<RunRecord>& runs);

// An interval as {estimate, lower, upper}, non-finite values as null.
nlohmann::json interval_json(double estimate, double lower, double upper);

}  // namespace thicket::app
