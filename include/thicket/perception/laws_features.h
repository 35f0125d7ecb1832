// Laws' texture-energy feature group of the monocular depth predictor (Dey, Shankar, Zeng et
// al., sec. "Monocular Depth Prediction": "Laws' masks describe the texture intensities", after
// Laws 1980 and Davies, "Machine Vision"; usage as in Michels, Saxena, Ng, ICML 2005 and Ross et
// al. 2013), plus the region's mean colour.
//
// The grey image has its local mean (a box of mean_window_px) removed, then nine 5x5 masks are
// applied. Each mask is the outer product of two of Laws' 1-D vectors L5 = [1 4 6 4 1]
// (level), E5 = [-1 -2 0 2 1] (edge), S5 = [-1 0 2 0 -1] (spot), R5 = [1 -4 6 -4 1] (ripple),
// each scaled to unit L1 norm, so a response is in grey levels and bounded by the input's
// range. Mask "AB" applies A down the columns (along y) and B along the rows (along x): E5L5
// responds to intensity changing with y (horizontal edges and stripes), L5E5 to vertical ones.
// The nine are the products of {L5, E5, S5} with one another, the 5-tap counterparts of the
// nine 3x3 products of L3, E3, S3 used by Michels et al., keeping the orientation pairs, except
// that L5L5 (a local average, near zero once the mean is removed, and covered by the mean
// colour) is replaced by R5R5 (ripple): in order L5E5, E5L5, L5S5, S5L5, E5E5, E5S5, S5E5,
// S5S5, R5R5.
//
// Per region (region_dims = 12): the mean absolute response of each mask (grey levels), then
// the mean colour in the chosen space: B, G, R (0..255), or CIE Lab as OpenCV scales it for
// 8-bit images (L 0..255, a and b offset by 128). All are means, so a column's values are the
// means of its patches (pool_over_regions, Pool::kMean).
#pragma once

#include <array>
#include <string>

#include "thicket/core/enum_names.h"
#include "thicket/perception/feature_group.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

// Colour space of the mean colour features; names: bgr, lab.
enum class LawsColour { kBgr, kLab };
const core::EnumNames<LawsColour>& enum_names(LawsColour);

struct LawsOptions {
  int mean_window_px = 15;               // side of the box window whose mean is removed first
  LawsColour colour = LawsColour::kBgr;  // mean colour space: bgr or lab
};

void describe(core::ConfigSchema& schema, const std::string& prefix, LawsOptions& opts);

class LawsFeatures : public FeatureGroup {
 public:
  static constexpr int kMasks = 9;
  // Mask names in feature order ("L5E5", "E5L5", ...).
  static const std::array<const char*, kMasks>& mask_names();

  // Throws core::ConfigError for options that break their rules (keys perception.laws.*).
  explicit LawsFeatures(const LawsOptions& opts = {});

  std::string name() const override { return "laws"; }
  int region_dims() const override { return kMasks + 3; }
  // Throws core::InputError when the frame's images are not 8-bit or not the grid's size.
  void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const override;

  const LawsOptions& options() const { return opts_; }

 private:
  const LawsOptions opts_;
};

}  // namespace thicket::perception
