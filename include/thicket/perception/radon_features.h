// Radon-transform feature group of the monocular depth predictor (Dey, Shankar, Zeng et al.,
// sec. "Monocular Depth Prediction": "the radon transform captures strong edges in a patch",
// after Michels, Saxena, Ng, ICML 2005, "High speed obstacle avoidance using monocular vision
// and reinforcement learning"; Helgason 1980 for the transform).
//
// Per region and angle, the region's map is projected (summed) along parallel lines; the two
// largest line sums are the features. The map is the Sobel gradient magnitude by default
// (grey levels per pixel): a strong straight edge is then a line of high values, and its
// projection along itself stands out from the projections at other angles, which spread it.
// "intensity" projects the grey image itself (0..255) instead.
//
// Angles: angle k of n is 90 + k * 180 / n degrees (modulo 180), the direction of the
// projection lines measured from the image x axis towards +y (image rows go down): 90 degrees
// sums along columns, 0 degrees along rows. The set starts at vertical lines so that vertical
// structure (tree trunks) is always sampled exactly, whatever the number of angles; with an odd
// number (15 by default) horizontal lines are not in the set. Lines are one pixel apart; a pixel
// goes to the line through its centre nearest to it. Line positions are laid out over the whole
// image, so the lines of a patch are the same as those of its column, and column sums are exactly
// the sums of patch sums.
//
// Normalisation: a line sum is divided by the longest chord of the region at that angle,
// min(width / |cos|, height / |sin|), i.e. the line's length when it runs across the whole
// region. A straight feature of value v crossing the whole region gives about v in a patch and
// in a column alike, so values do not grow with region size.
//
// Layout per region (region_dims = 2 * angles): [max_1(angle 0), max_2(angle 0),
// max_1(angle 1), ...], max_1 >= max_2.
#pragma once

#include <string>

#include "thicket/core/enum_names.h"
#include "thicket/perception/feature_group.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

// The projected map; names: gradient (Sobel magnitude), intensity (grey).
enum class RadonSource { kGradient, kIntensity };
const core::EnumNames<RadonSource>& enum_names(RadonSource);

struct RadonOptions {
  int angles = 15;  // projection angles, evenly spaced over [0, 180) degrees
  RadonSource source = RadonSource::kGradient;  // gradient (Sobel magnitude) or intensity
};

void describe(core::ConfigSchema& schema, const std::string& prefix, RadonOptions& opts);

class RadonFeatures : public FeatureGroup {
 public:
  // Throws core::ConfigError for options that break their rules (keys perception.radon.*).
  explicit RadonFeatures(const RadonOptions& opts = {});

  std::string name() const override { return "radon"; }
  int region_dims() const override { return 2 * opts_.angles; }
  // Throws core::InputError when the frame's grey image is not 8-bit or not the grid's size.
  void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const override;

  // The angle of projection k in degrees, in [0, 180): 90 + k * 180 / angles modulo 180.
  double angle_deg(int k) const;
  const RadonOptions& options() const { return opts_; }

 private:
  const RadonOptions opts_;
};

}  // namespace thicket::perception
