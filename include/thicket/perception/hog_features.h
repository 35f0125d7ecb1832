// Histogram-of-oriented-gradients feature group of the monocular depth predictor (Dey,
// Shankar, Zeng et al., sec. "Monocular Depth Prediction": "for each patch we compute the HoG
// feature in 9 orientation bins. We subdivide the patch into cells such that each resulting
// cell's side is at least half the width of the patch"; after Dalal and Triggs, CVPR 2005).
//
// Gradients are centred differences [-1 0 1] / 2 (Dalal and Triggs' choice: no smoothing), in
// grey levels per pixel; orientation is unsigned, atan2(gy, gx) modulo 180 degrees, measured
// from the image x axis towards +y. Bin b is centred on b * 180 / bins degrees (bin 0 holds
// horizontal gradients, i.e. vertical edges); a pixel votes its gradient magnitude into the two
// nearest bins, split linearly by angle.
//
// Every region is cut into cells_per_side x cells_per_side equal cells: for the patch these
// are the HoG cells (side patch_px / cells_per_side, at least half the patch width); a column
// or wide column is cut into the same number of cells (e.g. with 2: left and right half, top
// and bottom half), so region_dims = bins * cells_per_side^2 for every region. A cell's
// histogram is divided by its pixel count (mean magnitude per pixel and bin); the region's
// concatenated cell histograms v (cells row-major, top-left first, bins inside) are normalised
// like a HoG block: v / sqrt(|v|^2 + norm_floor^2). norm_floor (grey/px) keeps flat, noisy
// regions small instead of blowing their noise up to unit length; a constant image gives 0.
#pragma once

#include <string>

#include "thicket/perception/feature_group.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct HogOptions {
  int bins = 9;             // unsigned orientation bins over 180 degrees
  int cells_per_side = 2;   // 1 or 2 cells per region side (2: 8 px cells on 16 px patches)
  double norm_floor = 1.0;  // grey/px: regularises the L2 normalisation of a region
};

void describe(core::ConfigSchema& schema, const std::string& prefix, HogOptions& opts);

class HogFeatures : public FeatureGroup {
 public:
  // Throws core::InputError for bins outside 2..36, cells_per_side other than 1 or 2, or a
  // non-positive norm_floor.
  explicit HogFeatures(const HogOptions& opts = {});

  std::string name() const override { return "hog"; }
  int region_dims() const override {
    return opts_.bins * opts_.cells_per_side * opts_.cells_per_side;
  }
  // Throws core::InputError when the frame's grey image is not 8-bit or not the grid's size,
  // or when the patch side is not a multiple of cells_per_side.
  void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const override;

  const HogOptions& options() const { return opts_; }

 private:
  const HogOptions opts_;
};

}  // namespace thicket::perception
