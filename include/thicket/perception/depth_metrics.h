// Error measures of depth prediction per patch: the usual ones of monocular depth (Eigen,
// Puhrsch, Fergus 2014: RMSE, absolute relative error, log10 error, share within a factor
// 1.25) and the fatal error of Dey, Shankar, Zeng et al. (sec. "Multiple Predictions"): a
// near obstacle predicted far.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace thicket::perception {

struct DepthBinError {
  double min_m = 0, max_m = 0;  // true depth in [min_m, max_m)
  int count = 0;
  double rmse_m = 0;
  double mean_error_m = 0;  // predicted - true: > 0 predicts too far
};

struct DepthMetrics {
  int count = 0;
  double rmse_m = 0;
  double abs_rel = 0;     // mean |pred - true| / true
  double log10 = 0;       // mean |log10 pred - log10 true|
  double delta_1_25 = 0;  // share with max(pred / true, true / pred) < 1.25
  // Share of the patches truly nearer than near_m that are predicted farther than
  // far_factor times their true depth (NaN when there are none).
  double near_miss_rate = 0;
  int near_count = 0;
  std::vector<DepthBinError> per_bin;
};

struct DepthMetricOptions {
  double near_m = 5.0;        // "near" patches for the near-miss rate
  double far_factor = 1.5;    // predicted farther than this times the truth is a miss
  double bin_m = 5.0;         // width of the true-depth bins
  double max_depth_m = 30.0;  // the last bin ends here (labels are capped at it)
};

// predicted_m and true_m of the same length, positive and finite.
DepthMetrics depth_metrics(const Eigen::Ref<const Eigen::VectorXf>& predicted_m,
                           const Eigen::Ref<const Eigen::VectorXf>& true_m,
                           const DepthMetricOptions& opts = {});

}  // namespace thicket::perception
