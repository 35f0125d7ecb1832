// Feature groups of the monocular depth predictor (Dey, Shankar, Zeng et al., sec.
// "Monocular Depth Prediction"): each group describes every patch of the grid on its three
// regions (patch, column, wide column). A group is computed and timed alone: groups are the
// units that budgeted feature selection (Hu, Grubb, Bagnell, Hebert 2014) orders.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/perception/patch_grid.h"

namespace thicket::perception {

// One frame as the groups see it: the current image and the previous one (for flow), with
// the grey images made once.
struct FeatureFrame {
  cv::Mat bgr;        // CV_8UC3, current frame
  cv::Mat gray;       // CV_8UC1 of bgr
  cv::Mat prev_bgr;   // CV_8UC3, previous frame (same size); empty for groups of one frame
  cv::Mat prev_gray;  // CV_8UC1 of prev_bgr
};

// Throws core::InputError when the images are empty, not 8-bit colour or differ in size.
FeatureFrame make_feature_frame(const cv::Mat& prev_bgr, const cv::Mat& bgr);
// The current frame alone, for groups that do not use the previous one.
FeatureFrame make_feature_frame(const cv::Mat& bgr);

class FeatureGroup {
 public:
  virtual ~FeatureGroup() = default;
  // Short stable name, e.g. "hog"; used in model files and benchmark names.
  virtual std::string name() const = 0;
  // Number of features per region; a patch gets kRegionCount * region_dims() values.
  virtual int region_dims() const = 0;
  // Fills `out` (CV_32F, grid.patch_count() rows, kRegionCount * region_dims() columns):
  // row = patch index; columns [r * region_dims(), (r + 1) * region_dims()) hold region r.
  virtual void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const = 0;
  // Whether compute() reads the previous frame (flow does; the others see one image).
  virtual bool uses_previous_frame() const { return false; }
  int dims() const { return kRegionCount * region_dims(); }
};

// How a per-patch value combines into a column or wide column value. Patches are equal in
// size, so the mean of patch means is the region mean.
enum class Pool { kMean, kMin, kMax };

// per_patch: CV_32F, patch_count rows x k; ops: k entries. Returns patch_count x 3k with the
// patch, column and wide-column values in blocks of k (FeatureGroup::compute layout).
cv::Mat pool_over_regions(const cv::Mat& per_patch, const PatchGrid& grid,
                          const std::vector<Pool>& ops);

}  // namespace thicket::perception
