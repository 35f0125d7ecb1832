#include "thicket/perception/error_lut.h"

#include <algorithm>
#include <cmath>

#include "regression_internal.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

const core::EnumNames<LutLookup>& enum_names(LutLookup) {
  static const core::EnumNames<LutLookup> names{{"nearest", LutLookup::kNearest},
                                                {"linear", LutLookup::kLinear}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, ErrorLutOptions& o) {
  s.add(p + ".max_depth_m", &o.max_depth_m, "m",
        "last bin of the error look-up table (bins of 1 m from 0)")
      .min(1)
      .max(1000);
  s.add(p + ".min_samples", &o.min_samples, "",
        "samples a bin side needs, else it is filled from its neighbours")
      .min(1);
  s.add_enum(p + ".lookup", &o.lookup,
             "nearest: the rounded bin (the paper); linear: interpolated between bins");
}

namespace {

// The empty-bin rule of error_lut.h on one side.
std::vector<double> fill(const std::vector<double>& sum, const std::vector<int>& count,
                         int min_samples) {
  const int bins = static_cast<int>(sum.size());
  std::vector<double> v(sum.size());
  std::vector<int> with_data;
  for (int b = 0; b < bins; ++b) {
    if (count[b] >= min_samples) {
      v[b] = sum[b] / count[b];
      with_data.push_back(b);
    }
  }
  for (int b = 0; b < bins; ++b) {
    if (count[b] >= min_samples) continue;
    const auto above = std::upper_bound(with_data.begin(), with_data.end(), b);
    const bool has_hi = above != with_data.end();
    const bool has_lo = above != with_data.begin();
    if (has_lo && has_hi) {
      const int lo = *(above - 1), hi = *above;
      v[b] = v[lo] + (v[hi] - v[lo]) * (b - lo) / static_cast<double>(hi - lo);
    } else if (has_lo || has_hi) {
      const int k = has_hi ? *above : *(above - 1);
      v[b] = k > 0 ? v[k] * b / static_cast<double>(k) : v[k] + b;
    } else {
      v[b] = b;
    }
  }
  return v;
}

}  // namespace

ErrorLut ErrorLut::build(const Eigen::Ref<const Eigen::VectorXf>& predicted_m,
                         const Eigen::Ref<const Eigen::VectorXf>& true_m,
                         const ErrorLutOptions& opts) {
  core::validate(opts, "perception.depth.lut");
  if (predicted_m.size() != true_m.size() || predicted_m.size() == 0) {
    throw core::InputError("error lut: need as many true depths as predictions (got " +
                           std::to_string(predicted_m.size()) + " predictions and " +
                           std::to_string(true_m.size()) + " true depths), at least one");
  }
  ErrorLut lut;
  lut.min_samples_ = opts.min_samples;
  lut.lookup_ = opts.lookup;
  const auto bins = static_cast<std::size_t>(opts.max_depth_m + 1);
  lut.near_m_.assign(bins, 0.0);  // bin_of needs the size
  lut.count_.assign(bins, 0);
  lut.near_count_.assign(bins, 0);
  lut.far_count_.assign(bins, 0);
  std::vector<double> near_sum(bins, 0.0), far_sum(bins, 0.0);
  for (Eigen::Index i = 0; i < predicted_m.size(); ++i) {
    const double p = predicted_m[i], t = true_m[i];
    if (!std::isfinite(p) || !std::isfinite(t)) {
      throw core::InputError("error lut: sample " + std::to_string(i) + " is not finite");
    }
    const auto b = static_cast<std::size_t>(lut.bin_of(p));
    ++lut.count_[b];
    if (t < p) {
      ++lut.near_count_[b];
      near_sum[b] += t;
    } else if (t > p) {
      ++lut.far_count_[b];
      far_sum[b] += t;
    }
  }
  lut.near_m_ = fill(near_sum, lut.near_count_, opts.min_samples);
  lut.far_m_ = fill(far_sum, lut.far_count_, opts.min_samples);
  lut.near_any_ = lut.side_has_data(lut.near_count_);
  lut.far_any_ = lut.side_has_data(lut.far_count_);
  return lut;
}

int ErrorLut::bin_of(double predicted_m) const {
  if (!(predicted_m > 0.0)) return 0;
  const double r = std::round(predicted_m);
  return r >= max_depth_m() ? max_depth_m() : static_cast<int>(r);
}

double ErrorLut::value(const std::vector<double>& side, double p) const {
  if (lookup_ == LutLookup::kNearest) return side[static_cast<std::size_t>(bin_of(p))];
  const double q = std::clamp(p, 0.0, static_cast<double>(max_depth_m()));
  const int b0 = std::min(static_cast<int>(std::floor(q)), max_depth_m());
  const int b1 = std::min(b0 + 1, max_depth_m());
  const double f = q - b0;
  return (1.0 - f) * side[static_cast<std::size_t>(b0)] + f * side[static_cast<std::size_t>(b1)];
}

bool ErrorLut::side_has_data(const std::vector<int>& count) const {
  return std::any_of(count.begin(), count.end(), [&](int c) { return c >= min_samples_; });
}

double ErrorLut::near(double predicted_m) const {
  if (empty() || !near_any_ || !std::isfinite(predicted_m)) return predicted_m;
  return std::min(value(near_m_, predicted_m), predicted_m);
}

double ErrorLut::far(double predicted_m) const {
  if (empty() || !far_any_ || !std::isfinite(predicted_m)) return predicted_m;
  return std::max(value(far_m_, predicted_m), predicted_m);
}

Interpretations ErrorLut::interpret(const Eigen::Ref<const Eigen::VectorXf>& predicted_m) const {
  Interpretations out;
  out.nominal = predicted_m;
  out.near.resize(predicted_m.size());
  out.far.resize(predicted_m.size());
  for (Eigen::Index i = 0; i < predicted_m.size(); ++i) {
    const float p = predicted_m[i];
    // Clamped again in float, so that the order holds after rounding too.
    out.near[i] = std::min(static_cast<float>(near(p)), p);
    out.far[i] = std::max(static_cast<float>(far(p)), p);
  }
  return out;
}

namespace {

Eigen::MatrixXd row_of(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

void ErrorLut::write(cv::FileStorage& fs, const std::string& name) const {
  if (empty()) throw core::InputError("error lut: write before build or read");
  fs << name << "{";
  fs << "format_version" << kFormatVersion;
  fs << "max_depth_m" << max_depth_m();
  fs << "min_samples" << min_samples_;
  fs << "lookup" << core::enum_name(lookup_);
  detail::write_matrix(fs, "near_m", row_of(near_m_));
  detail::write_matrix(fs, "far_m", row_of(far_m_));
  const auto ints = [&](const std::string& key, const std::vector<int>& v) {
    cv::Mat m(1, static_cast<int>(v.size()), CV_32S);
    std::copy(v.begin(), v.end(), m.ptr<int>());
    fs << key << m;
  };
  ints("samples", count_);
  ints("near_samples", near_count_);
  ints("far_samples", far_count_);
  fs << "}";
}

ErrorLut ErrorLut::read(const cv::FileNode& node) {
  const std::string what = "error lut";
  detail::require_map(node, what);
  detail::check_version(node, kFormatVersion, what);
  const int max_depth = detail::read_int(node, "max_depth_m", what);
  if (max_depth < 1) throw core::InputError(what + ": max_depth_m must be >= 1");
  ErrorLut lut;
  lut.min_samples_ = detail::read_int(node, "min_samples", what);
  if (lut.min_samples_ < 1) throw core::InputError(what + ": min_samples must be >= 1");
  lut.lookup_ =
      core::enum_from_name<LutLookup>(detail::read_string(node, "lookup", what), what + ": lookup");
  const int bins = max_depth + 1;
  const auto doubles = [&](const std::string& key) {
    const Eigen::MatrixXd m = detail::read_matrix(node, key, what, 1, bins);
    return std::vector<double>(m.data(), m.data() + bins);
  };
  const auto counts = [&](const std::string& key) {
    const Eigen::MatrixXd m = detail::read_matrix(node, key, what, 1, bins);
    std::vector<int> v(static_cast<std::size_t>(bins));
    for (int b = 0; b < bins; ++b) {
      if (m(0, b) < 0.0 || m(0, b) != std::floor(m(0, b))) {
        throw core::InputError(what + ": key '" + key + "' must hold counts");
      }
      v[static_cast<std::size_t>(b)] = static_cast<int>(m(0, b));
    }
    return v;
  };
  lut.near_m_ = doubles("near_m");
  lut.far_m_ = doubles("far_m");
  lut.count_ = counts("samples");
  lut.near_count_ = counts("near_samples");
  lut.far_count_ = counts("far_samples");
  lut.near_any_ = lut.side_has_data(lut.near_count_);
  lut.far_any_ = lut.side_has_data(lut.far_count_);
  return lut;
}

}  // namespace thicket::perception
