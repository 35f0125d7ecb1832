// The "tree" feature group of the monocular depth predictor (Dey, Shankar, Zeng et al., sec.
// "Monocular Depth Prediction"): a per-pixel tree classifier (Li and Kitani, CVPR 2013; see
// tree_classifier.h) gives each pixel a probability of being tree; each region (patch,
// column, wide column) is described by the mean probability and the share of pixels whose
// probability is above 0.5.
#pragma once

#include <memory>
#include <string>

#include "thicket/perception/feature_group.h"
#include "thicket/perception/tree_classifier.h"

namespace thicket::perception {

class TreeFeatures : public FeatureGroup {
 public:
  static constexpr float kTreeThreshold = 0.5f;  // a pixel counts as tree above this

  // Throws core::InputError when the classifier is null or untrained.
  explicit TreeFeatures(std::shared_ptr<const TreePixelClassifier> classifier);

  std::string name() const override { return "tree"; }
  // Mean tree probability, share of pixels above kTreeThreshold.
  int region_dims() const override { return 2; }
  // Throws core::InputError when the frame's size differs from the grid's.
  void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const override;

 private:
  std::shared_ptr<const TreePixelClassifier> classifier_;
};

}  // namespace thicket::perception
