// The files of budgeted feature selection (Dey, Shankar, Zeng et al., sec. "Budgeted Feature
// Selection"; Hu, Grubb, Bagnell, Hebert 2014): costs.json of `thicket features time`, and
// the selection folder of `thicket features select`:
//   sequence.json       the order: each step's group, cumulative time (ms), held-out RMSE (m)
//   optimality.json     budget by budget, the greedy prefix against the best subset
//   sequence.png        held-out RMSE against cumulative time, the groups named on the curve
//   prefix_K.yml        the depth model on the first K groups (depth predict --budget-ms)
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "thicket/experiment/dataset.h"

namespace thicket::experiment {

inline constexpr int kCostsVersion = 1;     // costs.json format_version
inline constexpr int kSequenceVersion = 1;  // sequence.json format_version

struct GroupCost {
  std::string name;
  int dims = 0;
  double median_ms = 0.0;  // median time per frame, one thread
};

// costs.json: one cost per group of the manifest, checked against the set (`data`, for the
// hints); core::InputError when missing, malformed or timed on another set.
std::vector<GroupCost> read_costs(const std::filesystem::path& path,
                                  const std::filesystem::path& data, const DatasetManifest& m);

// The prefix of a selection folder that `depth predict --budget-ms` uses: the longest within
// budget_ms (<= 0: all). core::InputError when the budget is below the first group's cost.
struct PrefixChoice {
  std::string model_path;
  int prefix = 0;
  double cumulative_ms = 0.0;
  std::vector<std::string> groups;
};
PrefixChoice choose_prefix(const std::string& selection_dir, double budget_ms);

}  // namespace thicket::experiment
