// Multiple predictions from the error profile of the depth regressor (Dey, Shankar, Zeng et
// al., sec. "Multiple Predictions"): on a held-out split, for each predicted depth rounded to
// the nearest metre, the mean true depth of the samples that were truly nearer than predicted
// and of those truly farther, kept in a look-up table (LUT). At run time the LUT turns the
// nominal depth map into two more: near (the regressor over-predicted) and far.
//
// Bins: bin b holds predictions that round to b metres, b = 0 .. max_depth_m; predictions
// below 0 fall in bin 0, beyond max_depth_m in the last bin. A sample whose true depth equals
// its prediction counts in the bin but in neither side.
//
// Empty-bin rule, for the near and the far side separately: a bin with fewer than
// min_samples samples on that side is filled (a) by linear interpolation (in bin depth)
// between the nearest filled-by-data bins below and above; (b) with data on one side only, by
// the ratio to its depth of the nearest bin with data (value(b) = value(k) * b / k; from bin
// 0, by its offset value(0) + b), since depth errors grow with depth; (c) with no data in any
// bin of that side, the interpretation is the prediction itself (the table holds the bin
// depth).
//
// Look-up: lookup = nearest uses the bin of the rounded prediction (the paper); "linear"
// interpolates between the two neighbouring bin centres. Either way the result is clamped so
// that near(p) <= p <= far(p) always.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/core/enum_names.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

// Names: nearest, linear (also the text of the "lookup" key of a saved table).
enum class LutLookup { kNearest, kLinear };
const core::EnumNames<LutLookup>& enum_names(LutLookup);

struct ErrorLutOptions {
  int max_depth_m = 30;  // last bin: bins are 0, 1, ..., max_depth_m metres
  int min_samples = 10;  // fewer samples on a side of a bin: the empty-bin rule fills it
  LutLookup lookup = LutLookup::kNearest;  // nearest (rounded bin, the paper) or linear
};

void describe(core::ConfigSchema& schema, const std::string& prefix, ErrorLutOptions& opts);

// The three depth interpretations of a set of patches (metres).
struct Interpretations {
  Eigen::VectorXf nominal;  // the regressor's prediction
  Eigen::VectorXf near;     // the LUT's truly-nearer mean, <= nominal
  Eigen::VectorXf far;      // the LUT's truly-farther mean, >= nominal
};

class ErrorLut {
 public:
  static constexpr int kFormatVersion = 1;

  ErrorLut() = default;

  // From predictions and true depths of a held-out split (metres, same length, finite, at
  // least one sample). Throws core::InputError otherwise or for bad options.
  static ErrorLut build(const Eigen::Ref<const Eigen::VectorXf>& predicted_m,
                        const Eigen::Ref<const Eigen::VectorXf>& true_m,
                        const ErrorLutOptions& opts = {});

  bool empty() const { return near_m_.empty(); }
  int bin_count() const { return static_cast<int>(near_m_.size()); }
  int max_depth_m() const { return bin_count() - 1; }
  LutLookup lookup() const { return lookup_; }
  int min_samples() const { return min_samples_; }
  // The bin of a prediction: round to the nearest metre, clamped to 0 .. max_depth_m.
  int bin_of(double predicted_m) const;

  double near(double predicted_m) const;  // <= predicted_m
  double far(double predicted_m) const;   // >= predicted_m
  Interpretations interpret(const Eigen::Ref<const Eigen::VectorXf>& predicted_m) const;

  // Per bin, after the empty-bin rule (metres), and the counts the build saw.
  double near_of_bin(int b) const { return near_m_.at(static_cast<std::size_t>(b)); }
  double far_of_bin(int b) const { return far_m_.at(static_cast<std::size_t>(b)); }
  int samples(int b) const { return count_.at(static_cast<std::size_t>(b)); }
  int near_samples(int b) const { return near_count_.at(static_cast<std::size_t>(b)); }
  int far_samples(int b) const { return far_count_.at(static_cast<std::size_t>(b)); }
  // Whether the side's value came from data (else from the empty-bin rule).
  bool near_from_data(int b) const { return near_samples(b) >= min_samples_; }
  bool far_from_data(int b) const { return far_samples(b) >= min_samples_; }

  // A map `name`: format_version, max_depth_m, min_samples, lookup, near_m, far_m (1 x bins,
  // double), samples, near_samples, far_samples (1 x bins, int).
  void write(cv::FileStorage& fs, const std::string& name) const;
  // Reads what write() wrote; a missing key, a wrong size or a non-finite value is a
  // core::InputError naming the key.
  static ErrorLut read(const cv::FileNode& node);

 private:
  double value(const std::vector<double>& side, double predicted_m) const;
  bool side_has_data(const std::vector<int>& count) const;

  std::vector<double> near_m_, far_m_;
  std::vector<int> count_, near_count_, far_count_;
  bool near_any_ = false, far_any_ = false;  // some bin of the side has data
  int min_samples_ = 10;
  LutLookup lookup_ = LutLookup::kNearest;
};

}  // namespace thicket::perception
