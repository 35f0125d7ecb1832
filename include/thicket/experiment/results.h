// The tables of `thicket experiment`: one row per run and, per condition, the measures of
// Dey, Shankar, Zeng et al. (sec. "Experiments", their table and results figure) with 95 %
// confidence intervals (thicket/experiment/statistics.h).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thicket/experiment/episode_summary.h"
#include "thicket/experiment/plan.h"

namespace thicket::experiment {

struct RunRecord {
  std::string condition;  // the condition's name
  std::uint64_t seed = 0;
  std::string dir;         // relative to the experiment folder: runs/<condition>/seed-<n>
  EpisodeSummary summary;  // the run's summary.json
};

// Pooled counts and intervals of one condition's runs (see docs/cli.md, results.json).
// Wall-time measures (realtime factor, replan times) are kept apart under "timing".
nlohmann::json aggregate_condition(const ResolvedCondition& c, const std::vector<RunRecord>& runs);

struct ExperimentTables {
  std::string csv;       // results.csv: condition, seed, then every summary key (flattened)
  nlohmann::json json;   // results.json: the plan, per-condition aggregates and every run
  std::string markdown;  // table.md: conditions side by side
};
// `runs` in plan order (conditions, then seeds); `conditions` those of the plan, resolved.
ExperimentTables make_tables(const ExperimentPlan& plan,
                             const std::vector<ResolvedCondition>& conditions,
                             const std::vector<RunRecord>& runs);

// An interval as {estimate, lower, upper}, non-finite values as null.
nlohmann::json interval_json(double estimate, double lower, double upper);

}  // namespace thicket::experiment
