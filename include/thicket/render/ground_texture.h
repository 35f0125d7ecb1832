// Ground albedo fixed in world coordinates: either a baked, tileable leaf-litter (or snow)
// texture or an external image (e.g. a real aerial forest tile) at a given ground sample
// distance. Both are mip-mapped (Williams, "Pyramidal parametrics", SIGGRAPH 1983) so a
// distant patch of ground is averaged, not aliased.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/render/illumination.h"

namespace thicket::render {

class GroundTexture {
 public:
  // A baked procedural texture in the palette of `light`, `side_px` square at `gsd_m`.
  static GroundTexture procedural(const Illumination& light, std::uint32_t seed,
                                  int side_px = 1024, double gsd_m = 0.01);
  // An external colour image (tiled without end) at `gsd_m` metres per pixel; throws
  // core::InputError naming the file when it cannot be read.
  static GroundTexture from_image(const std::string& path, double gsd_m);

  // Albedo (linear RGB 0..1) at world (x, y) for a pixel footprint of `footprint_m`.
  Vec3 albedo(double x_m, double y_m, double footprint_m) const;
  double gsd_m() const { return gsd_m_; }

 private:
  GroundTexture(cv::Mat level0_bgr, double gsd_m);
  std::vector<cv::Mat> levels_;  // CV_8UC3 BGR, halving in size
  double gsd_m_;
};

}  // namespace thicket::render
