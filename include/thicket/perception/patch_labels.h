// Per-patch depth labels from a dense depth image (simulator depth or stereo depth), the
// regression targets of the depth predictor (Dey, Shankar, Zeng et al., sec. "Monocular Depth
// Prediction": labels per patch from stereo depth images).
// The label of a patch is a quantile of its valid pixels' depths, each capped at
// max_depth_m (sky, +inf, is capped too). The default, the lower quartile, makes a patch as
// near as its nearest quarter: a trunk covering a quarter of a patch makes the patch near.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/perception/patch_grid.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct PatchLabelOptions {
  double quantile = 0.25;            // quantile of a patch's pixel depths that labels it
  double max_depth_m = 30.0;         // farther pixels (and sky) count as this depth
  double min_valid_fraction = 0.25;  // a patch with fewer valid pixels gets no label (NaN)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, PatchLabelOptions& opts);

// depth_m: CV_32F, metres; +inf = sky or beyond range (valid, capped); NaN or <= 0 = unknown
// (e.g. no stereo match). Returns one label per patch in grid order; NaN where unknown.
std::vector<float> patch_depth_labels(const cv::Mat& depth_m, const PatchGrid& grid,
                                      const PatchLabelOptions& opts = {});

}  // namespace thicket::perception
