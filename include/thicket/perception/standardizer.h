// Per-feature standardisation of the regressors' inputs (Dey, Shankar, Zeng et al., sec.
// "Monocular Depth Prediction": the features of the patches feed a linear model and calibrated
// least squares; standardised features keep their normal equations well conditioned and make
// one ridge penalty mean the same for every feature). Part of every fitted model.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

namespace thicket::perception {

// Feature rows as the data set caches them: one sample per row, float, row-major (an
// Eigen::Map over a CV_32F cv::Mat binds without a copy).
using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using FeatureRows = Eigen::Ref<const RowMatrixXf>;
using TargetVector = Eigen::Ref<const Eigen::VectorXf>;

using FeatureMap = Eigen::Map<const RowMatrixXf, 0, Eigen::OuterStride<>>;
using TargetMap = Eigen::Map<const Eigen::VectorXf>;

class RowSource;  // row_source.h

// A view (no copy) of a CV_32FC1 matrix whose rows are samples, ROIs included; the matrix
// must outlive the view. core::InputError for another type.
FeatureMap feature_rows(const cv::Mat& m);
// A view of a continuous CV_32FC1 matrix of one column or one row. core::InputError else.
TargetMap target_vector(const cv::Mat& m);

class Standardizer {
 public:
  Standardizer() = default;

  // Mean and population standard deviation of every column, in double: per block of rows
  // its mean and sum of squared deviations (two passes over the block), blocks merged by
  // Chan, Golub and LeVeque's pairwise update, so one pass over a source suffices. A column
  // whose deviation is zero or below float resolution of its mean (std <= 1e-6 |mean|) is
  // constant: its scale is 1, so it standardises to 0.
  // Throws core::InputError for no rows, no columns or a non-finite value (naming its row).
  static Standardizer fit(FeatureRows x);
  static Standardizer fit(const RowSource& x);

  bool empty() const { return mean_.size() == 0; }
  int feature_count() const { return static_cast<int>(mean_.size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& scale() const { return scale_; }  // std, or 1 for constant columns

  // (x - mean) / scale per column, in float. Throws core::InputError when the column count
  // differs from feature_count() (the message gives both).
  void transform(FeatureRows x, RowMatrixXf& out) const;
  RowMatrixXf transform(FeatureRows x) const;

  // A map `name` with keys mean and scale (1 x n double matrices).
  void write(cv::FileStorage& fs, const std::string& name) const;
  // Reads what write() wrote; a missing key, a wrong size or a non-positive scale is a
  // core::InputError naming the key.
  static Standardizer read(const cv::FileNode& node);

 private:
  void cache();

  Eigen::VectorXd mean_, scale_;
  Eigen::RowVectorXf mean_f_, inv_scale_f_;  // float copies for transform
};

}  // namespace thicket::perception
