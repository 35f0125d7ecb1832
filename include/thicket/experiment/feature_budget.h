// `thicket features time | select`: the cost of every feature group on this machine and the
// anytime order of the groups by explained variance per millisecond (Dey, Shankar, Zeng et
// al., sec. "Budgeted Feature Selection"; Hu, Grubb, Bagnell, Hebert 2014;
// perception/feature_selection.h), written in the formats of
// thicket/experiment/selection_folder.h.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "thicket/experiment/settings.h"
#include "thicket/perception/feature_selection.h"

namespace thicket::experiment {

struct GroupTiming {
  std::string name;
  int dims = 0;
  double median_ms = 0, min_ms = 0, max_ms = 0;  // thread CPU time per frame
  double wall_median_ms = 0;                     // wall time per frame
  std::size_t samples = 0;                       // frames x repeats
};

struct FeatureTimes {
  std::vector<GroupTiming> groups;  // in the data set's order
  double total_ms = 0;              // sum of the medians
  int frames = 0, repeats = 0;
};

// Each group's time per frame (one thread, `frames` of the set's images spread over it, each
// `repeats` times) written to `out` (costs.json). core::InputError for a bad set or argument.
FeatureTimes time_feature_groups(const Settings& s, const std::string& data, int frames,
                                 int repeats, const std::filesystem::path& out, bool show_progress);

struct FeatureSelection {
  double constant_heldout_rmse_m = 0;            // no features: the training mean
  std::vector<perception::SelectionStep> steps;  // the greedy order
  std::vector<double> heldout_rmse_m;            // of the model on each prefix
  std::size_t budgets = 0;                       // budgets compared with the best subset
  double min_optimality_ratio = 1;               // lowest greedy / best explained variance
};

// The greedy order of the set's groups (method omp or fr) with costs from `costs_path` (""
// is DATA/costs.json), a model per prefix and the comparison with the best subset per budget
// into the folder `out_dir` (sequence.json, optimality.json, sequence.png, prefix_K.yml).
FeatureSelection select_feature_groups(const Settings& s, const std::string& data,
                                       const std::string& method, const std::string& costs_path,
                                       const std::filesystem::path& out_dir,
                                       const std::function<void(const std::string&)>& say = {});

}  // namespace thicket::experiment
