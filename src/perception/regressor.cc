#include "thicket/perception/regressor.h"

#include <chrono>
#include <cmath>
#include <opencv2/core/eigen.hpp>

#include "regression_internal.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

namespace {

template <class M>
void check_finite(const M& m, const std::string& what) {
  if (m.allFinite()) return;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        throw core::InputError(what + ": row " + std::to_string(r) +
                               (m.cols() > 1 ? " column " + std::to_string(c) : "") +
                               " is not finite");
      }
    }
  }
}

// The first non-finite value of the rows of a source, named by `what`.
void check_finite(const RowSource& x, const std::string& what) {
  x.for_each_block([&](Eigen::Index r0, FeatureRows block) {
    if (block.allFinite()) return;
    for (Eigen::Index r = 0; r < block.rows(); ++r) {
      for (Eigen::Index c = 0; c < block.cols(); ++c) {
        if (!std::isfinite(block(r, c))) {
          throw core::InputError(what + ": row " + std::to_string(r0 + r) + " column " +
                                 std::to_string(c) + " is not finite");
        }
      }
    }
  });
}

}  // namespace

FitReport Regressor::fit(FeatureRows x, TargetVector y, FeatureRows x_val, TargetVector y_val,
                         const IterationCallback& on_iteration) {
  const std::string what = type() + " regressor";
  check_finite(x, what + " training features");
  check_finite(x_val, what + " validation features");
  return fit_checked(MatrixRows(x), y, MatrixRows(x_val), y_val, on_iteration);
}

FitReport Regressor::fit(FeatureRows x, TargetVector y, const IterationCallback& on_iteration) {
  const RowMatrixXf no_rows(0, x.cols());
  const Eigen::VectorXf no_targets(0);
  return fit(x, y, no_rows, no_targets, on_iteration);
}

FitReport Regressor::fit(const RowSource& x, TargetVector y, const RowSource& x_val,
                         TargetVector y_val, const IterationCallback& on_iteration) {
  const std::string what = type() + " regressor";
  check_finite(x, what + " training features");
  check_finite(x_val, what + " validation features");
  return fit_checked(x, y, x_val, y_val, on_iteration);
}

FitReport Regressor::fit_checked(const RowSource& x, TargetVector y, const RowSource& x_val,
                                 TargetVector y_val, const IterationCallback& on_iteration) {
  const std::string what = type() + " regressor";
  if (x.rows() < 2 || x.cols() < 1) {
    throw core::InputError(what + ": need at least 2 training rows and 1 feature, got " +
                           std::to_string(x.rows()) + " x " + std::to_string(x.cols()));
  }
  if (y.size() != x.rows()) {
    throw core::InputError(what + ": " + std::to_string(y.size()) + " targets for " +
                           std::to_string(x.rows()) + " training rows");
  }
  if (x_val.rows() > 0 && x_val.cols() != x.cols()) {
    throw core::InputError(what + ": validation rows have " + std::to_string(x_val.cols()) +
                           " features, training rows " + std::to_string(x.cols()));
  }
  if (y_val.size() != x_val.rows()) {
    throw core::InputError(what + ": " + std::to_string(y_val.size()) + " targets for " +
                           std::to_string(x_val.rows()) + " validation rows");
  }
  check_finite(y, what + " training targets");
  check_finite(y_val, what + " validation targets");
  const auto t0 = std::chrono::steady_clock::now();
  FitReport report = do_fit(x, y, x_val, y_val, on_iteration);
  report.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

Eigen::VectorXf Regressor::predict(FeatureRows x) const {
  if (!fitted()) throw core::InputError(type() + " regressor: predict before fit or read");
  if (x.cols() != feature_count()) {
    throw core::InputError(type() + " regressor: expected " + std::to_string(feature_count()) +
                           " features per row, got " + std::to_string(x.cols()));
  }
  return do_predict(x);
}

Eigen::VectorXf Regressor::predict(const RowSource& x) const {
  if (!fitted()) throw core::InputError(type() + " regressor: predict before fit or read");
  if (x.rows() > 0 && x.cols() != feature_count()) {
    throw core::InputError(type() + " regressor: expected " + std::to_string(feature_count()) +
                           " features per row, got " + std::to_string(x.cols()));
  }
  Eigen::VectorXf out(x.rows());
  x.for_each_block([&](Eigen::Index r0, FeatureRows block) {
    if (block.rows() > 0) out.segment(r0, block.rows()) = do_predict(block);
  });
  return out;
}

std::string regressor_type(const cv::FileNode& node) {
  detail::require_map(node, "regressor");
  return detail::read_string(node, "type", "regressor");
}

namespace detail {

NormalEquations build_normal_equations(const Standardizer& s, const RowSource& x,
                                       const Eigen::VectorXd& target, double lambda) {
  const Eigen::Index d = s.feature_count();
  const double n = static_cast<double>(x.rows());
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(d, d);
  Eigen::VectorXd col_sum = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd zt_y = Eigen::VectorXd::Zero(d);
  Eigen::MatrixXd zd;
  for_each_block(s, x, [&](Eigen::Index r0, const RowMatrixXf& z) {
    zd = z.cast<double>();
    // The lower triangle in panels of 64 columns: half the products of a full z^T z at
    // general matrix-product speed (Eigen's rankUpdate is about 1.6 times slower here).
    for (Eigen::Index j = 0; j < d; j += 64) {
      const Eigen::Index w = std::min<Eigen::Index>(64, d - j);
      gram.block(j, j, d - j, w).noalias() += zd.rightCols(d - j).transpose() * zd.middleCols(j, w);
    }
    col_sum += zd.colwise().sum().transpose();
    zt_y.noalias() += zd.transpose() * target.segment(r0, z.rows());
  });
  Eigen::MatrixXd a(d + 1, d + 1);
  a.topLeftCorner(d, d) = gram.selfadjointView<Eigen::Lower>();
  a.topLeftCorner(d, d).diagonal().array() += n * std::max(lambda, 1e-10);
  a.topRightCorner(d, 1) = col_sum;
  a.bottomLeftCorner(1, d) = col_sum.transpose();
  a(d, d) = n;
  NormalEquations eq;
  eq.ldlt.compute(a);
  if (eq.ldlt.info() != Eigen::Success) {
    throw core::InputError("least squares: the normal equations could not be factorised");
  }
  eq.first_rhs.resize(d + 1);
  eq.first_rhs << zt_y, target.sum();
  return eq;
}

Eigen::VectorXd normal_rhs(const Standardizer& s, const RowSource& x, const Eigen::VectorXd& target,
                           const Eigen::VectorXd& yhat) {
  const Eigen::Index d = s.feature_count();
  Eigen::VectorXd zt_r = Eigen::VectorXd::Zero(d);
  Eigen::VectorXf r_f, part;
  for_each_block(s, x, [&](Eigen::Index r0, const RowMatrixXf& z) {
    r_f = (target.segment(r0, z.rows()) - yhat.segment(r0, z.rows())).cast<float>();
    part.noalias() = z.transpose() * r_f;
    zt_r += part.cast<double>();
  });
  Eigen::VectorXd rhs(d + 1);
  rhs << zt_r, (target - yhat).sum();
  return rhs;
}

void add_linear(const Standardizer& s, const RowSource& x, const Eigen::VectorXf& w, double c,
                Eigen::VectorXd& yhat) {
  Eigen::VectorXf part;
  for_each_block(s, x, [&](Eigen::Index r0, const RowMatrixXf& z) {
    part.noalias() = z * w;
    yhat.segment(r0, z.rows()) += part.cast<double>();
  });
  yhat.array() += c;
}

double rmse(const Eigen::VectorXd& yhat, TargetVector y) {
  if (y.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt((yhat - y.cast<double>()).squaredNorm() / static_cast<double>(y.size()));
}

cv::FileNode require(const cv::FileNode& node, const std::string& key, const std::string& what) {
  cv::FileNode n = node[key];
  if (n.empty() || n.isNone()) throw core::InputError(what + ": missing key '" + key + "'");
  return n;
}

void require_map(const cv::FileNode& node, const std::string& what) {
  if (node.empty() || !node.isMap()) throw core::InputError(what + ": not found or not a map");
}

int read_int(const cv::FileNode& node, const std::string& key, const std::string& what) {
  const cv::FileNode n = require(node, key, what);
  if (!n.isInt()) throw core::InputError(what + ": key '" + key + "' must be an integer");
  return static_cast<int>(n);
}

double read_double(const cv::FileNode& node, const std::string& key, const std::string& what) {
  const cv::FileNode n = require(node, key, what);
  if (!n.isReal() && !n.isInt()) {
    throw core::InputError(what + ": key '" + key + "' must be a number");
  }
  return static_cast<double>(n);
}

std::string read_string(const cv::FileNode& node, const std::string& key, const std::string& what) {
  const cv::FileNode n = require(node, key, what);
  if (!n.isString()) throw core::InputError(what + ": key '" + key + "' must be a string");
  return static_cast<std::string>(n);
}

Eigen::MatrixXd read_matrix(const cv::FileNode& node, const std::string& key,
                            const std::string& what, int rows, int cols) {
  const cv::FileNode n = require(node, key, what);
  // The header checked before OpenCV allocates what it declares (a damaged file may declare
  // any size): whole rows and cols, as many data as they make, one element type of one channel.
  if (!n.isMap()) {
    throw core::InputError(what + ": key '" + key +
                           "' must be an opencv-matrix (rows, cols, dt of one channel, data)");
  }
  const cv::FileNode r = n["rows"], c = n["cols"], d = n["data"], dt = n["dt"];
  const std::string type = dt.isString() ? static_cast<std::string>(dt) : "";
  if (!r.isInt() || !c.isInt() || !d.isSeq() || type.size() != 1 ||
      std::string("ucwsifd").find(type) == std::string::npos) {
    throw core::InputError(what + ": key '" + key +
                           "' must be an opencv-matrix (rows, cols, dt of one channel, data)");
  }
  const long long declared = static_cast<long long>(static_cast<int>(r)) * static_cast<int>(c);
  if (static_cast<int>(r) < 0 || static_cast<int>(c) < 0 ||
      declared != static_cast<long long>(d.size())) {
    throw core::InputError(
        what + ": key '" + key + "' declares " + std::to_string(static_cast<int>(r)) + " x " +
        std::to_string(static_cast<int>(c)) + " but holds " + std::to_string(d.size()) + " values");
  }
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.empty() || m.channels() != 1) {
    throw core::InputError(what + ": key '" + key + "' must be a one-channel matrix");
  }
  if ((rows >= 0 && m.rows != rows) || (cols >= 0 && m.cols != cols)) {
    throw core::InputError(what + ": key '" + key + "' is " + std::to_string(m.rows) + " x " +
                           std::to_string(m.cols) + ", expected " +
                           (rows >= 0 ? std::to_string(rows) : "any") + " x " +
                           (cols >= 0 ? std::to_string(cols) : "any"));
  }
  m.convertTo(m, CV_64F);
  Eigen::MatrixXd e;
  cv::cv2eigen(m, e);
  if (!e.allFinite()) throw core::InputError(what + ": key '" + key + "' is not finite");
  return e;
}

void write_matrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m) {
  cv::Mat c;
  cv::eigen2cv(m, c);
  fs << key << c;
}

void check_version(const cv::FileNode& node, int version, const std::string& what) {
  const int v = read_int(node, "format_version", what);
  if (v != version) {
    throw core::InputError(what + ": format_version " + std::to_string(v) + ", this build reads " +
                           std::to_string(version));
  }
}

}  // namespace detail

}  // namespace thicket::perception
