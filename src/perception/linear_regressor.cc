#include "thicket/perception/linear_regressor.h"

#include <chrono>

#include "regression_internal.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, RidgeOptions& o) {
  s.add(p + ".lambda", &o.lambda, "",
        "ridge penalty per training row on the standardised weights (intercept free)")
      .min(0.0)
      .max(1e6);
}

LinearRegressor::LinearRegressor(const RidgeOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.depth.regressor.linear");
}

FitReport LinearRegressor::do_fit(const RowSource& x, TargetVector y, const RowSource& x_val,
                                  TargetVector y_val, const IterationCallback& on_iteration) {
  const auto t0 = std::chrono::steady_clock::now();
  Standardizer s = Standardizer::fit(x);
  const Eigen::VectorXd target = y.cast<double>();
  const detail::NormalEquations eq = detail::build_normal_equations(s, x, target, opts_.lambda);
  const Eigen::VectorXd sol = eq.ldlt.solve(eq.first_rhs);
  if (!sol.allFinite()) throw core::InputError("linear regressor: the solution is not finite");
  const Eigen::Index d = x.cols();

  FitReport report;
  report.type = type();
  report.feature_count = static_cast<int>(d);
  report.train_rows = static_cast<int>(x.rows());
  report.validation_rows = static_cast<int>(x_val.rows());
  report.gram_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const Eigen::VectorXf w_f = sol.head(d).cast<float>();
  Eigen::VectorXd fit_train = Eigen::VectorXd::Zero(x.rows());
  detail::add_linear(s, x, w_f, sol[d], fit_train);
  IterationLoss loss;
  loss.iteration = 1;
  loss.train_rmse = detail::rmse(fit_train, y);
  if (x_val.rows() > 0) {
    Eigen::VectorXd fit_val = Eigen::VectorXd::Zero(x_val.rows());
    detail::add_linear(s, x_val, w_f, sol[d], fit_val);
    loss.validation_rmse = detail::rmse(fit_val, y_val);
  }
  report.iterations.push_back(loss);
  report.kept_iterations = 1;
  report.train_rmse = loss.train_rmse;
  report.validation_rmse = loss.validation_rmse;
  report.stop_reason = "closed form";
  if (on_iteration) on_iteration(loss);

  standardizer_ = std::move(s);
  w_ = sol.head(d);
  w_f_ = w_f;
  c_ = sol[d];
  return report;
}

Eigen::VectorXf LinearRegressor::do_predict(FeatureRows x) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(x.rows());
  detail::add_linear(standardizer_, MatrixRows(x), w_f_, c_, out);
  return out.cast<float>();
}

void LinearRegressor::write(cv::FileStorage& fs, const std::string& name) const {
  if (!fitted()) throw core::InputError("linear regressor: write before fit or read");
  fs << name << "{";
  fs << "type" << type();
  fs << "format_version" << kFormatVersion;
  fs << "feature_count" << feature_count();
  standardizer_.write(fs, "standardizer");
  detail::write_matrix(fs, "weights", w_.transpose());
  fs << "intercept" << c_;
  fs << "}";
}

void LinearRegressor::read(const cv::FileNode& node) {
  const std::string what = "linear regressor";
  detail::require_map(node, what);
  const std::string t = detail::read_string(node, "type", what);
  if (t != type()) throw core::InputError(what + ": the model is of type '" + t + "'");
  detail::check_version(node, kFormatVersion, what);
  const int d = detail::read_int(node, "feature_count", what);
  if (d < 1) throw core::InputError(what + ": feature_count must be positive");
  Standardizer s = Standardizer::read(detail::require(node, "standardizer", what));
  if (s.feature_count() != d) {
    throw core::InputError(what + ": standardizer has " + std::to_string(s.feature_count()) +
                           " features, feature_count says " + std::to_string(d));
  }
  const Eigen::MatrixXd w = detail::read_matrix(node, "weights", what, 1, d);
  const double c = detail::read_double(node, "intercept", what);
  standardizer_ = std::move(s);
  w_ = w.row(0).transpose();
  w_f_ = w_.cast<float>();
  c_ = c;
}

}  // namespace thicket::perception
