#include "thicket/perception/calibrated_least_squares.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "regression_internal.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, ClsOptions& o) {
  s.add(p + ".max_iterations", &o.max_iterations, "", "upper bound on the stages of CLS")
      .min(1)
      .max(1000);
  s.add(p + ".link_degree", &o.link_degree, "", "degree of the polynomial link (1: affine)")
      .min(1)
      .max(5);
  s.add(p + ".lambda", &o.lambda, "",
        "ridge penalty per training row on each stage's standardised weights")
      .min(0.0)
      .max(1e6);
  s.add(p + ".validation_fraction", &o.validation_fraction, "",
        "share of training rows held out (the last ones) when no validation split is given")
      .min(0.0)
      .max(0.9);
  s.add(p + ".patience", &o.patience, "",
        "iterations without improvement of the held-out loss before stopping")
      .min(1)
      .max(1000);
  s.add(p + ".min_improvement", &o.min_improvement, "",
        "relative fall of the held-out mean squared error that counts as an improvement")
      .min(0.0)
      .max(1.0);
}

namespace {

// Least squares of y on the powers 0..degree of u = (yhat - mean) / std, from power sums.
void fit_link(const Eigen::VectorXd& yhat, const Eigen::VectorXd& y, int degree,
              CalibratedLeastSquares::Stage& st) {
  const double n = static_cast<double>(yhat.size());
  const double center = yhat.mean();
  double sd = std::sqrt((yhat.array() - center).square().sum() / n);
  if (!(sd > 1e-12 * std::max(1.0, std::abs(center)))) sd = 1.0;
  const int k = degree;
  Eigen::VectorXd pow_sum = Eigen::VectorXd::Zero(2 * k + 1);
  Eigen::VectorXd y_pow_sum = Eigen::VectorXd::Zero(k + 1);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  Eigen::VectorXd pw(2 * k + 1);
  for (Eigen::Index i = 0; i < yhat.size(); ++i) {
    const double u = (yhat[i] - center) / sd;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    pw[0] = 1.0;
    for (int j = 1; j <= 2 * k; ++j) pw[j] = pw[j - 1] * u;
    pow_sum += pw;
    y_pow_sum += y[i] * pw.head(k + 1);
  }
  Eigen::MatrixXd m(k + 1, k + 1);
  for (int a = 0; a <= k; ++a) {
    for (int b = 0; b <= k; ++b) m(a, b) = pow_sum[a + b];
  }
  // A whisper of ridge on the non-constant terms keeps a degenerate prediction solvable.
  for (int a = 1; a <= k; ++a) m(a, a) += 1e-9 * n;
  st.link_center = center;
  st.link_scale = sd;
  st.link_lo = lo;
  st.link_hi = hi;
  st.link_coeffs = m.ldlt().solve(y_pow_sum);
}

struct Split {
  const RowSource& x_train;
  const RowSource& x_val;
  TargetVector y_train, y_val;
};

}  // namespace

CalibratedLeastSquares::CalibratedLeastSquares(const ClsOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.depth.regressor.cls");
}

double CalibratedLeastSquares::apply_link(const Stage& st, double yhat) {
  const double u = (yhat - st.link_center) / st.link_scale;
  const double e = std::clamp(u, st.link_lo, st.link_hi);
  double p = 0.0, dp = 0.0;
  for (Eigen::Index j = st.link_coeffs.size() - 1; j >= 0; --j) {
    dp = dp * e + p;
    p = p * e + st.link_coeffs[j];
  }
  return u == e ? p : p + dp * (u - e);
}

FitReport CalibratedLeastSquares::do_fit(const RowSource& x, TargetVector y, const RowSource& x_val,
                                         TargetVector y_val,
                                         const IterationCallback& on_iteration) {
  const ClsOptions& o = opts_;
  if (o.max_iterations < 1 || o.link_degree < 1 || o.patience < 1 ||
      !(o.validation_fraction >= 0.0 && o.validation_fraction <= 0.9) || !(o.lambda >= 0.0)) {
    throw core::InputError(
        "cls regressor: options need max_iterations >= 1, link_degree >= 1, patience >= 1, "
        "0 <= validation_fraction <= 0.9, lambda >= 0");
  }
  const auto t0 = std::chrono::steady_clock::now();
  // The held-out split: passed in, or the last rows of the training rows.
  Eigen::Index n_train = x.rows();
  bool carved = false;
  if (x_val.rows() == 0 && o.validation_fraction > 0.0) {
    const auto n_val = static_cast<Eigen::Index>(
        std::llround(o.validation_fraction * static_cast<double>(x.rows())));
    if (n_val >= 1 && x.rows() - n_val >= 2) {
      n_train = x.rows() - n_val;
      carved = true;
    }
  }
  const RowRange head(x, 0, n_train), tail(x, n_train, x.rows());
  const Split sp = carved ? Split{head, tail, y.head(n_train), y.tail(x.rows() - n_train)}
                          : Split{x, x_val, y, y_val};
  const bool has_val = sp.x_val.rows() > 0;
  const Eigen::Index d = x.cols();

  Standardizer s = Standardizer::fit(sp.x_train);
  const Eigen::VectorXd yd = sp.y_train.cast<double>();
  const detail::NormalEquations eq = detail::build_normal_equations(s, sp.x_train, yd, o.lambda);

  FitReport report;
  report.type = type();
  report.feature_count = static_cast<int>(d);
  report.train_rows = static_cast<int>(sp.x_train.rows());
  report.validation_rows = static_cast<int>(sp.x_val.rows());
  report.validation_carved = carved;
  report.gram_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Eigen::VectorXd rhs = eq.first_rhs;
  Eigen::VectorXd yhat = Eigen::VectorXd::Zero(sp.x_train.rows());
  Eigen::VectorXd yhat_val = Eigen::VectorXd::Zero(sp.x_val.rows());
  std::vector<Stage> stages;
  double best = std::numeric_limits<double>::infinity();
  int best_t = 0, since_improved = 0;
  for (int t = 1; t <= o.max_iterations; ++t) {
    // (a) the residual on the features, (b) the link on the prediction.
    const Eigen::VectorXd sol = eq.ldlt.solve(rhs);
    Stage st;
    st.weights = sol.head(d);
    st.intercept = sol[d];
    const Eigen::VectorXf w_f = st.weights.cast<float>();
    detail::add_linear(s, sp.x_train, w_f, st.intercept, yhat);
    if (has_val) detail::add_linear(s, sp.x_val, w_f, st.intercept, yhat_val);
    fit_link(yhat, yd, o.link_degree, st);
    for (Eigen::Index i = 0; i < yhat.size(); ++i) yhat[i] = apply_link(st, yhat[i]);
    for (Eigen::Index i = 0; i < yhat_val.size(); ++i) {
      yhat_val[i] = apply_link(st, yhat_val[i]);
    }
    IterationLoss loss;
    loss.iteration = t;
    loss.train_rmse = detail::rmse(yhat, sp.y_train);
    if (has_val) loss.validation_rmse = detail::rmse(yhat_val, sp.y_val);
    const double crit = has_val ? loss.validation_rmse : loss.train_rmse;
    if (!std::isfinite(crit) || !st.weights.allFinite() || !st.link_coeffs.allFinite()) {
      report.stop_reason = "the loss is not finite";
      break;
    }
    report.iterations.push_back(loss);
    stages.push_back(std::move(st));
    if (on_iteration) on_iteration(loss);
    const double mse = crit * crit;
    if (mse < best) {
      since_improved = mse < best * (1.0 - o.min_improvement) ? 0 : since_improved + 1;
      best = mse;
      best_t = t;
    } else {
      ++since_improved;
    }
    if (since_improved >= o.patience) {
      report.stop_reason =
          has_val ? "held-out loss stopped falling" : "training loss stopped falling";
      break;
    }
    if (t == o.max_iterations) {
      report.stop_reason = "max_iterations reached";
      break;
    }
    rhs = detail::normal_rhs(s, sp.x_train, yd, yhat);
  }
  if (best_t == 0) throw core::InputError("cls regressor: the first stage has no finite loss");
  stages.resize(best_t);
  report.kept_iterations = best_t;
  report.train_rmse = report.iterations[best_t - 1].train_rmse;
  report.validation_rmse = report.iterations[best_t - 1].validation_rmse;

  standardizer_ = std::move(s);
  stages_ = std::move(stages);
  cache();
  return report;
}

void CalibratedLeastSquares::cache() {
  const Eigen::Index d = feature_count();
  weights_f_.resize(d, static_cast<Eigen::Index>(stages_.size()));
  for (std::size_t t = 0; t < stages_.size(); ++t) {
    weights_f_.col(static_cast<Eigen::Index>(t)) = stages_[t].weights.cast<float>();
  }
}

Eigen::VectorXf CalibratedLeastSquares::do_predict(FeatureRows x) const {
  Eigen::VectorXf out(x.rows());
  RowMatrixXf zw;
  detail::for_each_block(standardizer_, MatrixRows(x), [&](Eigen::Index r0, const RowMatrixXf& z) {
    zw.noalias() = z * weights_f_;
    for (Eigen::Index i = 0; i < z.rows(); ++i) {
      double v = 0.0;
      for (std::size_t t = 0; t < stages_.size(); ++t) {
        const Stage& st = stages_[t];
        v = (v + static_cast<double>(zw(i, static_cast<Eigen::Index>(t)))) + st.intercept;
        v = apply_link(st, v);
      }
      out[r0 + i] = static_cast<float>(v);
    }
  });
  return out;
}

void CalibratedLeastSquares::write(cv::FileStorage& fs, const std::string& name) const {
  if (!fitted()) throw core::InputError("cls regressor: write before fit or read");
  const auto n = static_cast<Eigen::Index>(stages_.size());
  const Eigen::Index d = feature_count();
  const Eigen::Index k = stages_.front().link_coeffs.size();
  Eigen::MatrixXd w(n, d), coeffs(n, k), link(n, 5);
  for (Eigen::Index t = 0; t < n; ++t) {
    const Stage& st = stages_[static_cast<std::size_t>(t)];
    w.row(t) = st.weights.transpose();
    coeffs.row(t) = st.link_coeffs.transpose();
    link.row(t) << st.intercept, st.link_center, st.link_scale, st.link_lo, st.link_hi;
  }
  fs << name << "{";
  fs << "type" << type();
  fs << "format_version" << kFormatVersion;
  fs << "feature_count" << static_cast<int>(d);
  fs << "link_degree" << static_cast<int>(k - 1);
  fs << "stage_count" << static_cast<int>(n);
  standardizer_.write(fs, "standardizer");
  detail::write_matrix(fs, "weights", w);
  detail::write_matrix(fs, "intercepts", link.col(0));
  detail::write_matrix(fs, "link_center", link.col(1));
  detail::write_matrix(fs, "link_scale", link.col(2));
  detail::write_matrix(fs, "link_lo", link.col(3));
  detail::write_matrix(fs, "link_hi", link.col(4));
  detail::write_matrix(fs, "link_coeffs", coeffs);
  fs << "}";
}

void CalibratedLeastSquares::read(const cv::FileNode& node) {
  const std::string what = "cls regressor";
  detail::require_map(node, what);
  const std::string t = detail::read_string(node, "type", what);
  if (t != type()) throw core::InputError(what + ": the model is of type '" + t + "'");
  detail::check_version(node, kFormatVersion, what);
  const int d = detail::read_int(node, "feature_count", what);
  const int degree = detail::read_int(node, "link_degree", what);
  const int n = detail::read_int(node, "stage_count", what);
  if (d < 1 || degree < 1 || n < 1) {
    throw core::InputError(what + ": feature_count, link_degree and stage_count must be >= 1");
  }
  Standardizer s = Standardizer::read(detail::require(node, "standardizer", what));
  if (s.feature_count() != d) {
    throw core::InputError(what + ": standardizer has " + std::to_string(s.feature_count()) +
                           " features, feature_count says " + std::to_string(d));
  }
  const Eigen::MatrixXd w = detail::read_matrix(node, "weights", what, n, d);
  const Eigen::MatrixXd c = detail::read_matrix(node, "intercepts", what, n, 1);
  const Eigen::MatrixXd center = detail::read_matrix(node, "link_center", what, n, 1);
  const Eigen::MatrixXd scale = detail::read_matrix(node, "link_scale", what, n, 1);
  const Eigen::MatrixXd lo = detail::read_matrix(node, "link_lo", what, n, 1);
  const Eigen::MatrixXd hi = detail::read_matrix(node, "link_hi", what, n, 1);
  const Eigen::MatrixXd coeffs = detail::read_matrix(node, "link_coeffs", what, n, degree + 1);
  std::vector<Stage> stages(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Stage& st = stages[static_cast<std::size_t>(i)];
    st.weights = w.row(i).transpose();
    st.intercept = c(i, 0);
    st.link_center = center(i, 0);
    st.link_scale = scale(i, 0);
    st.link_lo = lo(i, 0);
    st.link_hi = hi(i, 0);
    st.link_coeffs = coeffs.row(i).transpose();
    if (!(st.link_scale > 0.0) || !(st.link_lo <= st.link_hi)) {
      throw core::InputError(what + ": stage " + std::to_string(i) +
                             " needs link_scale > 0 and link_lo <= link_hi");
    }
  }
  standardizer_ = std::move(s);
  stages_ = std::move(stages);
  cache();
}

}  // namespace thicket::perception
