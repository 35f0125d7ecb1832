#include "thicket/perception/row_source.h"

#include <algorithm>
#include <string>

#include "thicket/core/errors.h"

namespace thicket::perception {

MatrixRows::MatrixRows(FeatureRows x, Eigen::Index block_rows)
    : x_(x), block_rows_(std::max<Eigen::Index>(1, block_rows)) {}

void MatrixRows::for_each_block(const RowBlockFunction& f) const {
  for (Eigen::Index r0 = 0; r0 < x_.rows(); r0 += block_rows_) {
    const Eigen::Index n = std::min(block_rows_, x_.rows() - r0);
    f(r0, x_.middleRows(r0, n));
  }
}

RowRange::RowRange(const RowSource& source, Eigen::Index begin, Eigen::Index end)
    : source_(source), begin_(begin), end_(end) {
  if (begin < 0 || end < begin || end > source.rows()) {
    throw core::InputError("rows [" + std::to_string(begin) + ", " + std::to_string(end) +
                           ") of a source of " + std::to_string(source.rows()) + " rows");
  }
}

void RowRange::for_each_block(const RowBlockFunction& f) const {
  if (begin_ == end_) return;
  source_.for_each_block([&](Eigen::Index r0, FeatureRows block) {
    const Eigen::Index lo = std::max(r0, begin_), hi = std::min(r0 + block.rows(), end_);
    if (lo < hi) f(lo - begin_, block.middleRows(lo - r0, hi - lo));
  });
}

RowMatrixXf collect_rows(const RowSource& source) {
  RowMatrixXf out(source.rows(), source.cols());
  Eigen::Index seen = 0;
  source.for_each_block([&](Eigen::Index r0, FeatureRows block) {
    if (r0 != seen || r0 + block.rows() > out.rows() || block.cols() != out.cols()) {
      throw core::InputError("rows of a source: blocks out of order or of another width");
    }
    out.middleRows(r0, block.rows()) = block;
    seen += block.rows();
  });
  if (seen != out.rows()) throw core::InputError("rows of a source: fewer rows than it says");
  return out;
}

}  // namespace thicket::perception
