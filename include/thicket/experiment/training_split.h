// The training split of the depth predictor's data sets (shared by `depth train` and
// `features select`): rows with a usable label, divided into held-out frames (early stopping,
// the error look-up table of Dey, Shankar, Zeng et al., sec. "Multiple Predictions", and the
// held-out errors) and the rest.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/experiment/dataset.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/feature_set.h"
#include "thicket/perception/standardizer.h"

namespace thicket::experiment {

// Rows of `x` (and their labels) whose label is finite and positive, split into those of
// held-out frames and the rest.
struct Split {
  perception::RowMatrixXf x_train, x_val;
  Eigen::VectorXf y_train, y_val;
};
Split split_rows(const cv::Mat& x, const cv::Mat& y, int patches,
                 const std::vector<bool>& held_out_frame);

// The layout of `names` (in that order) with the dims of the set's groups.
perception::FeatureLayout layout_of(const DatasetManifest& m,
                                    const std::vector<std::string>& names);

// The frames held out for early stopping, the LUT and held-out errors, stratified over clutter
// and illumination so that the error table sees every light and density: in each (density,
// illumination) stratum, the last tenth of its forests (at least one; whole forests, so that
// neighbouring frames of one flight are not on both sides), or, for a stratum of one forest,
// the last tenth of that forest's frames.
std::vector<bool> held_out_frames(const DatasetManifest& m);

}  // namespace thicket::experiment
