// Ridge linear regression, the baseline of the monocular depth predictor (Dey, Shankar, Zeng
// et al., sec. "Monocular Depth Prediction": "just linear regression", against which
// calibrated least squares lowered the error by 10 %). Closed form on standardised features
// with an unpenalised intercept:
//   minimise (1/n) sum_i (y_i - c - z_i . w)^2 + lambda |w|^2,  z = standardised features.
#pragma once

#include <string>

#include "thicket/perception/regressor.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct RidgeOptions {
  // Penalty per training row on the standardised weights (so it does not change with the
  // number of rows); 1e-3 shrinks a weight of unit-variance features by about 0.1 %. A floor
  // of 1e-10 keeps the normal equations definite for constant or duplicated features.
  double lambda = 1e-3;
};

void describe(core::ConfigSchema& schema, const std::string& prefix, RidgeOptions& opts);

class LinearRegressor final : public Regressor {
 public:
  static constexpr int kFormatVersion = 1;

  explicit LinearRegressor(const RidgeOptions& opts = {});

  std::string type() const override { return "linear"; }
  const RidgeOptions& options() const { return opts_; }
  // In standardised units: prediction = intercept + standardised(x) . weights.
  const Eigen::VectorXd& weights() const { return w_; }
  double intercept() const { return c_; }

  // Keys: type, format_version, feature_count, standardizer, weights (1 x n), intercept.
  void write(cv::FileStorage& fs, const std::string& name) const override;
  void read(const cv::FileNode& node) override;

 protected:
  // The validation rows, if any, are only scored; the fit uses every training row.
  FitReport do_fit(const RowSource& x, TargetVector y, const RowSource& x_val, TargetVector y_val,
                   const IterationCallback& on_iteration) override;
  Eigen::VectorXf do_predict(FeatureRows x) const override;

 private:
  const RidgeOptions opts_;
  Eigen::VectorXd w_;
  Eigen::VectorXf w_f_;  // float copy used by predict
  double c_ = 0.0;
};

}  // namespace thicket::perception
