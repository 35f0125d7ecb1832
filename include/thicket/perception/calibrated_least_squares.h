// Calibrated least squares (CLS): Agarwal, Kakade, Karampatziakis, Song, Valiant 2013, "Least
// squares revisited: scalable approaches for multi-class prediction", Algorithm 2, the fast
// non-linear regressor of Dey, Shankar, Zeng et al. (sec. "Monocular Depth Prediction", "Fast
// Non-linear Prediction"). With yhat_0 = 0, for t = 1, 2, ...:
//   (a) W_t, c_t = ridge least squares of the residual y - yhat_{t-1} on the standardised
//       features z (with intercept); yhat' = yhat_{t-1} + c_t + z . W_t;
//   (b) g_t = least squares of y on a polynomial of yhat' (the calibration, or link);
//       yhat_t = g_t(yhat').
// Neither step can raise the training loss. Iterations stop when the held-out loss stops
// falling (or at max_iterations); the model keeps the stages up to the best held-out loss,
// and prediction replays them: (W_1, g_1), (W_2, g_2), ...
//
// Speed: the normal equations of every stage share one Gram matrix z^T z (accumulated in
// double in blocks of rows, factorised once by LDLT); a stage costs one pass for z^T r and
// one for the update of yhat (float products within a block of rows, summed in double). Link: on u
// = (yhat' - mean) / std of the training predictions (well conditioned), a polynomial of
// link_degree; outside the range of u seen in training it continues as the tangent line at the end,
// so that a cubic cannot run away.
#pragma once

#include <string>
#include <vector>

#include "thicket/perception/regressor.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct ClsOptions {
  int max_iterations = 30;  // upper bound on the stages T
  int link_degree = 3;      // degree of the polynomial link g_t (1: affine)
  double lambda = 1e-6;     // ridge penalty per training row on each stage's weights
  // Share of the training rows held out for early stopping when no validation split is
  // passed: the last rows (a contiguous block, so that neighbouring patches of one frame are
  // not on both sides). 0: no held-out rows; the training loss then decides.
  double validation_fraction = 0.1;
  int patience = 3;  // stop after this many iterations without an improvement
  // A relative fall of the held-out mean squared error below this does not count as an
  // improvement (for patience); the kept stage count is still the best seen.
  double min_improvement = 1e-4;
};

void describe(core::ConfigSchema& schema, const std::string& prefix, ClsOptions& opts);

class CalibratedLeastSquares final : public Regressor {
 public:
  static constexpr int kFormatVersion = 1;

  // One stage: the linear step and the link that follows it.
  struct Stage {
    Eigen::VectorXd weights;  // on standardised features
    double intercept = 0.0;
    double link_center = 0.0;  // u = (yhat' - link_center) / link_scale
    double link_scale = 1.0;
    double link_lo = 0.0, link_hi = 0.0;  // range of u in training
    Eigen::VectorXd link_coeffs;          // g(u) = sum_k coeffs[k] u^k
  };

  explicit CalibratedLeastSquares(const ClsOptions& opts = {});

  std::string type() const override { return "cls"; }
  const ClsOptions& options() const { return opts_; }
  const std::vector<Stage>& stages() const { return stages_; }

  // The link of a stage at a prediction yhat' (polynomial inside the training range of u,
  // tangent line outside).
  static double apply_link(const Stage& stage, double yhat);

  // Keys: type, format_version, feature_count, link_degree, stage_count, standardizer,
  // weights (stages x n), intercepts, link_center, link_scale, link_lo, link_hi (stages x 1),
  // link_coeffs (stages x (link_degree + 1)); all double.
  void write(cv::FileStorage& fs, const std::string& name) const override;
  void read(const cv::FileNode& node) override;

 protected:
  FitReport do_fit(const RowSource& x, TargetVector y, const RowSource& x_val, TargetVector y_val,
                   const IterationCallback& on_iteration) override;
  Eigen::VectorXf do_predict(FeatureRows x) const override;

 private:
  void cache();

  const ClsOptions opts_;
  std::vector<Stage> stages_;
  RowMatrixXf weights_f_;  // n x stages, float copy for the prediction product
};

}  // namespace thicket::perception
