// `thicket depth train | eval`: the monocular depth predictor (Dey, Shankar, Zeng et al., sec.
// "Depth Prediction") trained on a data set of `thicket dataset generate`
// (thicket/experiment/dataset.h) with the training split of training_split.h, and its three
// interpretations (nominal, near, far; sec. "Multiple Predictions") scored on a set's
// ground-truth labels.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "thicket/experiment/settings.h"
#include "thicket/perception/depth_metrics.h"
#include "thicket/perception/depth_model.h"

namespace thicket::experiment {

struct DepthTraining {
  perception::FitReport report;      // iterations kept, why the fit stopped, time
  perception::DepthMetrics heldout;  // on the held-out frames
};

// A depth model on the set's `groups` (comma list, "" all) with `regressor` ("" takes
// perception.depth.regressor.kind) saved to `out`. The features stream from the set's files
// (dataset_rows.h): memory holds a block of rows and a few numbers per patch, whatever the
// number of frames. core::InputError for a bad set or argument.
DepthTraining train_depth_model(const Settings& s, const std::string& data,
                                const std::string& regressor, const std::string& groups,
                                const std::filesystem::path& out,
                                const std::function<void(const std::string&)>& say = {});

struct DepthEvaluation {
  std::vector<std::pair<std::string, perception::DepthMetrics>> interpretations;  // nominal..
};

// The model's metrics on every labelled patch of the set, written to `out` (metrics.json);
// the features stream as in train_depth_model.
DepthEvaluation evaluate_depth_model(const std::string& model_path, const std::string& data,
                                     const std::filesystem::path& out, bool show_progress);

}  // namespace thicket::experiment
