#include "thicket/perception/standardizer.h"

#include <cmath>
#include <opencv2/core/eigen.hpp>

#include "regression_internal.h"
#include "thicket/core/errors.h"
#include "thicket/perception/row_source.h"

namespace thicket::perception {

namespace {

// The first non-finite value of a block whose first row is row r0 of the source.
[[noreturn]] void throw_non_finite(Eigen::Index r0, FeatureRows x) {
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      if (!std::isfinite(x(r, c))) {
        throw core::InputError("features: row " + std::to_string(r0 + r) + " column " +
                               std::to_string(c) + " is not finite");
      }
    }
  }
  throw core::InputError("features: a sum overflowed (values too large)");
}

}  // namespace

FeatureMap feature_rows(const cv::Mat& m) {
  if (m.empty()) return {nullptr, 0, 0, Eigen::OuterStride<>(0)};
  if (m.type() != CV_32FC1 || m.dims != 2) {
    throw core::InputError("features: expected a one-channel float (CV_32FC1) matrix");
  }
  return {m.ptr<float>(), m.rows, m.cols,
          Eigen::OuterStride<>(static_cast<Eigen::Index>(m.step1()))};
}

TargetMap target_vector(const cv::Mat& m) {
  if (m.empty()) return {nullptr, 0};
  if (m.type() != CV_32FC1 || m.dims != 2 || !m.isContinuous() || (m.rows != 1 && m.cols != 1)) {
    throw core::InputError("targets: expected a continuous CV_32FC1 matrix of one row or column");
  }
  return {m.ptr<float>(), static_cast<Eigen::Index>(m.total())};
}

Standardizer Standardizer::fit(FeatureRows x) { return fit(MatrixRows(x)); }

Standardizer Standardizer::fit(const RowSource& x) {
  if (x.rows() == 0 || x.cols() == 0) {
    throw core::InputError("features: need at least one row and one column, got " +
                           std::to_string(x.rows()) + " x " + std::to_string(x.cols()));
  }
  const Eigen::Index d = x.cols();
  Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(d);
  Eigen::RowVectorXd m2 = Eigen::RowVectorXd::Zero(d);  // sum of squared deviations
  Eigen::RowVectorXd block_mean(d), block_m2(d);
  double n = 0.0;
  x.for_each_block([&](Eigen::Index r0, FeatureRows b) {
    if (b.rows() == 0) return;
    if (b.cols() != d) {
      throw core::InputError("features: a block of " + std::to_string(b.cols()) +
                             " columns in rows of " + std::to_string(d));
    }
    if (!b.allFinite()) throw_non_finite(r0, b);
    const double nb = static_cast<double>(b.rows());
    block_mean.setZero();
    for (Eigen::Index r = 0; r < b.rows(); ++r) block_mean += b.row(r).cast<double>();
    block_mean /= nb;
    block_m2.setZero();
    for (Eigen::Index r = 0; r < b.rows(); ++r) {
      block_m2 += (b.row(r).cast<double>() - block_mean).array().square().matrix();
    }
    const double total = n + nb;
    const Eigen::RowVectorXd delta = block_mean - mean;
    mean += delta * (nb / total);
    m2 += block_m2 + delta.array().square().matrix() * (n * nb / total);
    n = total;
  });
  if (n != static_cast<double>(x.rows())) {
    throw core::InputError("features: the source gave " + std::to_string(n) + " rows of " +
                           std::to_string(x.rows()));
  }
  if (!mean.allFinite() || !m2.allFinite()) {
    throw core::InputError("features: a sum overflowed (values too large)");
  }
  Standardizer s;
  s.mean_ = mean.transpose();
  s.scale_.resize(d);
  for (Eigen::Index c = 0; c < d; ++c) {
    const double sd = std::sqrt(m2[c] / n);
    s.scale_[c] = (sd == 0.0 || sd <= 1e-6 * std::abs(mean[c])) ? 1.0 : sd;
  }
  s.cache();
  return s;
}

void Standardizer::cache() {
  mean_f_ = mean_.transpose().cast<float>();
  inv_scale_f_ = scale_.transpose().cwiseInverse().cast<float>();
}

void Standardizer::transform(FeatureRows x, RowMatrixXf& out) const {
  if (x.cols() != feature_count()) {
    throw core::InputError("features: expected " + std::to_string(feature_count()) +
                           " features per row, got " + std::to_string(x.cols()));
  }
  out.resize(x.rows(), x.cols());
  out.array() = (x.rowwise() - mean_f_).array().rowwise() * inv_scale_f_.array();
}

RowMatrixXf Standardizer::transform(FeatureRows x) const {
  RowMatrixXf out;
  transform(x, out);
  return out;
}

void Standardizer::write(cv::FileStorage& fs, const std::string& name) const {
  fs << name << "{";
  detail::write_matrix(fs, "mean", mean_.transpose());
  detail::write_matrix(fs, "scale", scale_.transpose());
  fs << "}";
}

Standardizer Standardizer::read(const cv::FileNode& node) {
  const std::string what = "standardizer";
  detail::require_map(node, what);
  Standardizer s;
  const Eigen::MatrixXd mean = detail::read_matrix(node, "mean", what, 1, -1);
  const Eigen::MatrixXd scale = detail::read_matrix(node, "scale", what, 1, -1);
  if (mean.cols() != scale.cols() || mean.cols() == 0) {
    throw core::InputError("standardizer: mean has " + std::to_string(mean.cols()) +
                           " columns and scale " + std::to_string(scale.cols()));
  }
  if (!mean.allFinite() || !(scale.array() > 0.0).all() || !scale.allFinite()) {
    throw core::InputError("standardizer: mean must be finite and scale finite and positive");
  }
  s.mean_ = mean.row(0).transpose();
  s.scale_ = scale.row(0).transpose();
  s.cache();
  return s;
}

}  // namespace thicket::perception
