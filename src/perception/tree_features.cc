#include "thicket/perception/tree_features.h"

#include <vector>

#include "thicket/core/errors.h"

namespace thicket::perception {

TreeFeatures::TreeFeatures(std::shared_ptr<const TreePixelClassifier> classifier)
    : classifier_(std::move(classifier)) {
  if (!classifier_ || !classifier_->trained()) {
    throw core::InputError("tree features: the tree classifier is missing or not trained");
  }
}

void TreeFeatures::compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const {
  if (frame.bgr.cols != grid.width_px() || frame.bgr.rows != grid.height_px()) {
    throw core::InputError("tree features: image is " + std::to_string(frame.bgr.cols) + "x" +
                           std::to_string(frame.bgr.rows) + ", the patch grid is " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()));
  }
  const cv::Mat p = classifier_->probability(frame.bgr);
  const int side = grid.patch_px();
  std::vector<double> sum(grid.patch_count(), 0.0);
  std::vector<int> above(grid.patch_count(), 0);
  for (int y = 0; y < p.rows; ++y) {
    const float* row = p.ptr<float>(y);
    for (int c = 0; c < grid.cols(); ++c) {
      const float* v = row + c * side;
      float s = 0.0f;
      int n = 0;
      for (int x = 0; x < side; ++x) {
        s += v[x];
        n += v[x] > kTreeThreshold ? 1 : 0;
      }
      const int k = grid.index(y / side, c);
      sum[k] += s;
      above[k] += n;
    }
  }
  const double area = static_cast<double>(side) * side;
  cv::Mat per_patch(grid.patch_count(), 2, CV_32F);
  for (int k = 0; k < grid.patch_count(); ++k) {
    per_patch.at<float>(k, 0) = static_cast<float>(sum[k] / area);
    per_patch.at<float>(k, 1) = static_cast<float>(above[k] / area);
  }
  out = pool_over_regions(per_patch, grid, {Pool::kMean, Pool::kMean});
}

}  // namespace thicket::perception
