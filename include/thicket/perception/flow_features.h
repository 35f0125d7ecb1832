// Optical-flow feature group (Dey, Shankar, Zeng et al., sec. "Monocular Depth Prediction",
// "Optical flow"; after Ross et al. 2013): Farneback dense flow from the previous frame to the
// current one, and per region the mean, minimum and maximum flow magnitude, the mean of each
// component and the mean magnitude relative to the frame's median magnitude (which does not
// change with the speed of the camera, only with the layout of the scene).
#pragma once

#include "thicket/perception/feature_group.h"
#include "thicket/perception/optical_flow.h"

namespace thicket::perception {

class FlowFeatures : public FeatureGroup {
 public:
  // Throws core::ConfigError for options that break their rules (keys perception.flow.*).
  explicit FlowFeatures(const FlowOptions& opts = {});
  std::string name() const override { return "flow"; }
  int region_dims() const override { return 6; }
  void compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const override;
  bool uses_previous_frame() const override { return true; }

 private:
  const FlowOptions opts_;
};

}  // namespace thicket::perception
