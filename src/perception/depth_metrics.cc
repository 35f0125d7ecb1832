#include "thicket/perception/depth_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "thicket/core/errors.h"

namespace thicket::perception {

DepthMetrics depth_metrics(const Eigen::Ref<const Eigen::VectorXf>& predicted_m,
                           const Eigen::Ref<const Eigen::VectorXf>& true_m,
                           const DepthMetricOptions& o) {
  if (predicted_m.size() != true_m.size() || true_m.size() == 0) {
    throw core::InputError("depth metrics: need equally many predicted and true depths (got " +
                           std::to_string(predicted_m.size()) + " and " +
                           std::to_string(true_m.size()) + ")");
  }
  const int bins = std::max(1, static_cast<int>(std::ceil(o.max_depth_m / o.bin_m)));
  DepthMetrics m;
  m.per_bin.resize(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) {
    m.per_bin[b].min_m = b * o.bin_m;
    m.per_bin[b].max_m = (b + 1) * o.bin_m;
  }
  double se = 0, rel = 0, l10 = 0;
  int within = 0, misses = 0;
  for (Eigen::Index i = 0; i < true_m.size(); ++i) {
    const double p = predicted_m[i], t = true_m[i];
    if (!(p > 0) || !(t > 0) || !std::isfinite(p) || !std::isfinite(t)) {
      throw core::InputError("depth metrics: depths must be positive and finite");
    }
    const double e = p - t;
    se += e * e;
    rel += std::abs(e) / t;
    l10 += std::abs(std::log10(p) - std::log10(t));
    within += std::max(p / t, t / p) < 1.25;
    if (t < o.near_m) {
      ++m.near_count;
      misses += p > o.far_factor * t;
    }
    const int b = std::clamp(static_cast<int>(t / o.bin_m), 0, bins - 1);
    auto& bin = m.per_bin[b];
    ++bin.count;
    bin.rmse_m += e * e;
    bin.mean_error_m += e;
  }
  const double n = static_cast<double>(true_m.size());
  m.count = static_cast<int>(true_m.size());
  m.rmse_m = std::sqrt(se / n);
  m.abs_rel = rel / n;
  m.log10 = l10 / n;
  m.delta_1_25 = within / n;
  m.near_miss_rate = m.near_count > 0 ? static_cast<double>(misses) / m.near_count
                                      : std::numeric_limits<double>::quiet_NaN();
  for (auto& bin : m.per_bin) {
    if (bin.count == 0) continue;
    bin.rmse_m = std::sqrt(bin.rmse_m / bin.count);
    bin.mean_error_m /= bin.count;
  }
  return m;
}

}  // namespace thicket::perception
