// Structure-tensor feature group of the monocular depth predictor (Dey, Shankar, Zeng et al.,
// sec. "Monocular Depth Prediction": "the structure tensor describes the local texture of a
// patch", after Harris and Stephens 1988, "A combined corner and edge detector"; usage as in
// Ross et al. 2013, "Learning monocular reactive UAV control in cluttered natural
// environments").
//
// Per pixel: J = box_w * [gx^2, gx gy; gx gy, gy^2], gx and gy the Sobel derivatives in grey
// levels per pixel (kernel scaled by 1/8), box_w a box mean over window_px x window_px.
// Eigenvalues l1 >= l2 >= 0 ((grey/px)^2), coherence (l1 - l2) / (l1 + l2) in [0, 1] (0 where
// the trace l1 + l2 is below min_trace: flat areas have no structure, however faint noise is
// oriented), and the orientation of the dominant gradient, 0.5 atan2(2 Jxy, Jxx - Jyy), unsigned
// in [0, 180) degrees, measured from the image x axis towards +y.
//
// Per region (region_dims = orientation_bins + 3), all means over the region's pixels, so the
// values of a column are the means of its patches (pool_over_regions, Pool::kMean):
//   [0, bins)  orientation histogram: the mean over pixels of coherence * [pixel in bin b];
//              bin b is centred on b * 180 / bins degrees (bin 0 holds horizontal gradients,
//              i.e. vertical edges; with 8 bins, bin 4 holds vertical gradients);
//   bins + 0   mean l1, bins + 1 mean l2 ((grey/px)^2), bins + 2 mean coherence.
#pragma once

#include <string>

#include "thicket/perception/feature_group.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct StructureTensorOptions {
  int window_px = 5;         // side of the box window that smooths the tensor (odd)
  int orientation_bins = 8;  // orientation histogram bins over 180 degrees
  double min_trace = 1.0;    // (grey/px)^2: below this tensor trace a pixel has no structure
};

void describe(core::ConfigSchema& schema, const std::string& prefix, StructureTensorOptions& opts);

class StructureTensorFeatures : public FeatureGroup {
 public:
  // Throws core::InputError for an even or non-positive window, fewer than 2 bins or a
  // negative min_trace.
  explicit StructureTensorFeatures(const StructureTensorOptions& opts = {});

  std::string name() const override { return "structure_tensor"; }
  int region_dims() const override { return opts_.orientation_bins + 3; }
  // Throws core::InputError when the frame's grey image is not 8-bit or not the grid's size.
  void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const override;

  const StructureTensorOptions& options() const { return opts_; }

 private:
  const StructureTensorOptions opts_;
};

}  // namespace thicket::perception
