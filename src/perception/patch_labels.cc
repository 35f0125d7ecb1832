#include "thicket/perception/patch_labels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, PatchLabelOptions& o) {
  s.add(p + ".quantile", &o.quantile, "", "quantile of a patch's pixel depths that labels it")
      .min(0)
      .max(1);
  s.add(p + ".max_depth_m", &o.max_depth_m, "m", "farther pixels and sky count as this depth")
      .min(1);
  s.add(p + ".min_valid_fraction", &o.min_valid_fraction, "",
        "a patch with fewer valid pixels is unlabelled")
      .min(0, true)
      .max(1);
}

std::vector<float> patch_depth_labels(const cv::Mat& depth_m, const PatchGrid& grid,
                                      const PatchLabelOptions& o) {
  if (depth_m.type() != CV_32FC1 || depth_m.cols != grid.width_px() ||
      depth_m.rows != grid.height_px()) {
    throw core::InputError("patch labels: depth image must be CV_32F of " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()));
  }
  const float cap = static_cast<float>(o.max_depth_m);
  std::vector<float> labels(static_cast<std::size_t>(grid.patch_count()));
  std::vector<float> values;
  for (int p = 0; p < grid.patch_count(); ++p) {
    const cv::Rect r = grid.patch_rect(p);
    values.clear();
    for (int y = r.y; y < r.y + r.height; ++y) {
      const float* row = depth_m.ptr<float>(y);
      for (int x = r.x; x < r.x + r.width; ++x) {
        const float d = row[x];
        if (std::isnan(d) || d <= 0.0f) continue;
        values.push_back(std::min(d, cap));
      }
    }
    const double valid = static_cast<double>(values.size()) / r.area();
    if (values.empty() || valid < o.min_valid_fraction) {
      labels[p] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const auto k = static_cast<std::size_t>(o.quantile * (values.size() - 1));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    labels[p] = values[k];
  }
  return labels;
}

}  // namespace thicket::perception
