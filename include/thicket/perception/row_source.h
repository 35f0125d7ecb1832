// Feature rows read in blocks, so that the regressors of the depth predictor (Dey, Shankar,
// Zeng et al., sec. "Monocular Depth Prediction"; calibrated least squares after Agarwal,
// Kakade, Karampatziakis, Song, Valiant 2013, Algorithm 2) can be fitted on data sets larger
// than memory: every step of their fits (the standardisation, the Gram matrix of the normal
// equations, each stage's z^T r and z w) is a sum over rows, so a pass over blocks of rows is
// all they need. A source over a matrix in memory (MatrixRows) keeps the in-memory API; a
// source over a data set's feature files streams them (thicket/experiment/dataset_rows.h).
#pragma once

#include <Eigen/Core>
#include <functional>

#include "thicket/perception/standardizer.h"

namespace thicket::perception {

// Called with the index (in the source) of a block's first row and the block's rows.
using RowBlockFunction = std::function<void(Eigen::Index first_row, FeatureRows block)>;

class RowSource {
 public:
  virtual ~RowSource() = default;

  virtual Eigen::Index rows() const = 0;
  virtual Eigen::Index cols() const = 0;

  // One pass: f on consecutive blocks, in order, that together hold every row exactly once
  // (a block may be empty; its rows are valid only during the call). A source may be passed
  // over any number of times and gives the same rows every time. Errors of reading (a file
  // that changed under it) are core::InputError.
  virtual void for_each_block(const RowBlockFunction& f) const = 0;
};

// Rows in memory (which must outlive the source), in blocks of block_rows.
class MatrixRows final : public RowSource {
 public:
  static constexpr Eigen::Index kDefaultBlockRows = 2048;

  explicit MatrixRows(FeatureRows x, Eigen::Index block_rows = kDefaultBlockRows);

  Eigen::Index rows() const override { return x_.rows(); }
  Eigen::Index cols() const override { return x_.cols(); }
  void for_each_block(const RowBlockFunction& f) const override;

 private:
  FeatureRows x_;
  Eigen::Index block_rows_;
};

// Rows [begin, end) of another source (which must outlive this one); a pass reads the whole
// of the other source.
class RowRange final : public RowSource {
 public:
  RowRange(const RowSource& source, Eigen::Index begin, Eigen::Index end);

  Eigen::Index rows() const override { return end_ - begin_; }
  Eigen::Index cols() const override { return source_.cols(); }
  void for_each_block(const RowBlockFunction& f) const override;

 private:
  const RowSource& source_;
  Eigen::Index begin_, end_;
};

// Every row of a source in one matrix (tests and small sources).
RowMatrixXf collect_rows(const RowSource& source);

}  // namespace thicket::perception
