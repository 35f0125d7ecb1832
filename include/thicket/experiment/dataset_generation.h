// `thicket dataset generate`: frame pairs rendered along training flights through generated
// forests (Dey, Shankar, Zeng et al., sec. "Depth Prediction": the predictor's training data),
// per-patch depth labels (ground truth or stereo) and the cached feature groups, in the layout
// of thicket/experiment/dataset.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "thicket/experiment/settings.h"

namespace thicket::experiment {

struct DatasetLog {
  std::function<void(const std::string&)> say;  // a line of what is being done (may be empty)
  bool progress = false;                        // progress bars on stderr
};

// `frames` frame pairs with `labels` ("groundtruth" or "stereo") labels and the features of
// `groups` (names of perception::feature_group_names(); a model of a budgeted prefix needs no
// more) into `out_dir` (built aside and renamed into place), seeded by `seed`, on OpenCV's
// thread count; returns the folder. Features go to their files frame by frame
// (core::FloatMatrixWriter): memory does not grow with `frames` but for the labels (a float per
// patch). core::InputError on bad arguments or settings (sim.dataset.*).
std::filesystem::path generate_dataset(const Settings& s, int frames, const std::string& labels,
                                       const std::vector<std::string>& groups, std::uint64_t seed,
                                       const std::filesystem::path& out_dir,
                                       const DatasetLog& log = {});

}  // namespace thicket::experiment
