#include "thicket/perception/feature_group.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "thicket/core/errors.h"

namespace thicket::perception {

FeatureFrame make_feature_frame(const cv::Mat& prev_bgr, const cv::Mat& bgr) {
  if (bgr.empty() || prev_bgr.empty()) throw core::InputError("feature frame: an image is empty");
  if (bgr.type() != CV_8UC3 || prev_bgr.type() != CV_8UC3) {
    throw core::InputError("feature frame: images must be 8-bit colour (BGR)");
  }
  if (bgr.size() != prev_bgr.size()) {
    throw core::InputError("feature frame: previous image is " + std::to_string(prev_bgr.cols) +
                           "x" + std::to_string(prev_bgr.rows) + ", current is " +
                           std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  }
  FeatureFrame f;
  f.bgr = bgr;
  f.prev_bgr = prev_bgr;
  cv::cvtColor(bgr, f.gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(prev_bgr, f.prev_gray, cv::COLOR_BGR2GRAY);
  return f;
}

FeatureFrame make_feature_frame(const cv::Mat& bgr) {
  if (bgr.empty()) throw core::InputError("feature frame: the image is empty");
  if (bgr.type() != CV_8UC3)
    throw core::InputError("feature frame: images must be 8-bit colour (BGR)");
  FeatureFrame f;
  f.bgr = bgr;
  cv::cvtColor(bgr, f.gray, cv::COLOR_BGR2GRAY);
  return f;
}

cv::Mat pool_over_regions(const cv::Mat& per_patch, const PatchGrid& grid,
                          const std::vector<Pool>& ops) {
  const int k = per_patch.cols;
  CV_Assert(per_patch.type() == CV_32F && per_patch.rows == grid.patch_count() &&
            static_cast<int>(ops.size()) == k);
  // Column values first: pool the patches of each column.
  cv::Mat column(grid.cols(), k, CV_32F);
  for (int c = 0; c < grid.cols(); ++c) {
    for (int j = 0; j < k; ++j) {
      float acc = ops[j] == Pool::kMin ? 1e30f : ops[j] == Pool::kMax ? -1e30f : 0.0f;
      for (int r = 0; r < grid.rows(); ++r) {
        const float v = per_patch.at<float>(grid.index(r, c), j);
        acc = ops[j] == Pool::kMin   ? std::min(acc, v)
              : ops[j] == Pool::kMax ? std::max(acc, v)
                                     : acc + v;
      }
      column.at<float>(c, j) = ops[j] == Pool::kMean ? acc / grid.rows() : acc;
    }
  }
  cv::Mat wide(grid.cols(), k, CV_32F);
  for (int c = 0; c < grid.cols(); ++c) {
    const auto [c0, c1] = grid.wide_column_span(c);
    for (int j = 0; j < k; ++j) {
      float acc = column.at<float>(c0, j);
      for (int cc = c0 + 1; cc < c1; ++cc) {
        const float v = column.at<float>(cc, j);
        acc = ops[j] == Pool::kMin   ? std::min(acc, v)
              : ops[j] == Pool::kMax ? std::max(acc, v)
                                     : acc + v;
      }
      wide.at<float>(c, j) = ops[j] == Pool::kMean ? acc / (c1 - c0) : acc;
    }
  }
  cv::Mat out(grid.patch_count(), 3 * k, CV_32F);
  for (int p = 0; p < grid.patch_count(); ++p) {
    const int c = grid.col_of(p);
    per_patch.row(p).copyTo(out.row(p).colRange(0, k));
    column.row(c).copyTo(out.row(p).colRange(k, 2 * k));
    wide.row(c).copyTo(out.row(p).colRange(2 * k, 3 * k));
  }
  return out;
}

}  // namespace thicket::perception
