// Shared numerics and model-file helpers of the regressors (not a public header).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <opencv2/core.hpp>
#include <string>

#include "thicket/perception/row_source.h"
#include "thicket/perception/standardizer.h"

namespace thicket::perception::detail {

// Calls f(first_row, z) for consecutive blocks of standardised rows of a source.
template <class F>
void for_each_block(const Standardizer& s, const RowSource& x, F&& f) {
  RowMatrixXf z;
  x.for_each_block([&](Eigen::Index r0, FeatureRows block) {
    if (block.rows() == 0) return;
    s.transform(block, z);
    f(r0, static_cast<const RowMatrixXf&>(z));
  });
}

// Normal equations of ridge least squares on standardised features plus an unpenalised
// intercept, factorised once: [z^T z + n lambda I, z^T 1; 1^T z, n].
struct NormalEquations {
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  Eigen::VectorXd first_rhs;  // rhs() of the target passed to build (same pass)
};

// lambda below 1e-10 is raised to 1e-10. One pass over x.
NormalEquations build_normal_equations(const Standardizer& s, const RowSource& x,
                                       const Eigen::VectorXd& target, double lambda);

// [z^T r; sum r] of the residual r = target - yhat. The product is float within a block of
// rows (the residual is what it is, no cancellation follows), summed over blocks in double.
// One pass over x.
Eigen::VectorXd normal_rhs(const Standardizer& s, const RowSource& x, const Eigen::VectorXd& target,
                           const Eigen::VectorXd& yhat);

// yhat += c + z w. One pass over x.
void add_linear(const Standardizer& s, const RowSource& x, const Eigen::VectorXf& w, double c,
                Eigen::VectorXd& yhat);

double rmse(const Eigen::VectorXd& yhat, TargetVector y);

// Model-file helpers: `what` names the map in messages ("regressor 'cls'").
cv::FileNode require(const cv::FileNode& node, const std::string& key, const std::string& what);
void require_map(const cv::FileNode& node, const std::string& what);
int read_int(const cv::FileNode& node, const std::string& key, const std::string& what);
double read_double(const cv::FileNode& node, const std::string& key, const std::string& what);
std::string read_string(const cv::FileNode& node, const std::string& key, const std::string& what);
// A CV_64F (or integer) matrix of rows x cols (-1: any), as double.
Eigen::MatrixXd read_matrix(const cv::FileNode& node, const std::string& key,
                            const std::string& what, int rows, int cols);
void write_matrix(cv::FileStorage& fs, const std::string& key, const Eigen::MatrixXd& m);
// format_version equal to `version`, else an InputError naming both.
void check_version(const cv::FileNode& node, int version, const std::string& what);

}  // namespace thicket::perception::detail
