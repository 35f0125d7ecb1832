#include "thicket/perception/flow_features.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/statistics.h"

namespace thicket::perception {

FlowFeatures::FlowFeatures(const FlowOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.flow");
}

void FlowFeatures::compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const {
  if (frame.gray.cols != grid.width_px() || frame.gray.rows != grid.height_px()) {
    throw core::InputError("flow features: the frame is " + std::to_string(frame.gray.cols) + "x" +
                           std::to_string(frame.gray.rows) + ", the patch grid " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()));
  }
  if (frame.prev_gray.empty()) {
    throw core::InputError("flow features: the frame has no previous image");
  }
  const cv::Mat flow = compute_flow(frame.prev_gray, frame.gray, opts_);
  std::vector<cv::Mat> uv;
  cv::split(flow, uv);
  cv::Mat magnitude;
  cv::magnitude(uv[0], uv[1], magnitude);

  // Median magnitude of the frame from a coarse sample (every 4th pixel each way).
  std::vector<double> sample;
  sample.reserve(static_cast<std::size_t>(magnitude.total() / 16 + 1));
  for (int y = 0; y < magnitude.rows; y += 4) {
    const float* row = magnitude.ptr<float>(y);
    for (int x = 0; x < magnitude.cols; x += 4) sample.push_back(row[x]);
  }
  const auto median = static_cast<float>(core::quantile(std::move(sample), 0.5));
  const float inv_median = 1.0f / std::max(median, 0.05f);

  cv::Mat per_patch(grid.patch_count(), region_dims(), CV_32F);
  for (int p = 0; p < grid.patch_count(); ++p) {
    const cv::Rect r = grid.patch_rect(p);
    double lo = 0, hi = 0;
    cv::minMaxLoc(magnitude(r), &lo, &hi);
    const float mean_mag = static_cast<float>(cv::mean(magnitude(r))[0]);
    float* f = per_patch.ptr<float>(p);
    f[0] = mean_mag;
    f[1] = static_cast<float>(lo);
    f[2] = static_cast<float>(hi);
    f[3] = static_cast<float>(cv::mean(uv[0](r))[0]);
    f[4] = static_cast<float>(cv::mean(uv[1](r))[0]);
    f[5] = mean_mag * inv_median;
  }
  out = pool_over_regions(
      per_patch, grid,
      {Pool::kMean, Pool::kMin, Pool::kMax, Pool::kMean, Pool::kMean, Pool::kMean});
}

}  // namespace thicket::perception
