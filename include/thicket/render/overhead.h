// Top view of a forest for people: trees to scale (trunks at their diameter, crowns and
// bushes as translucent discs), a 1 m (or 10 m) grid, a scale bar and the axes.
#pragma once

#include <opencv2/core.hpp>

#include "thicket/world/forest.h"
#include "thicket/world/generator.h"

namespace thicket::render {

struct OverheadOptions {
  double px_per_m = 0;      // 0: fit the longer side into max_side_px
  int max_side_px = 1600;   // largest image side when fitting
  bool show_crowns = true;  // draw crown foliage (above flight height)
};

class OverheadMap {
 public:
  OverheadMap(const world::Forest& forest, const world::Rect& area,
              const OverheadOptions& opts = {});
  // Pixel of a world point (x forward is right, y left is up).
  cv::Point to_px(const core::Vec2& p_world) const;
  double px_per_m() const { return px_per_m_; }
  cv::Mat& image() { return image_; }

 private:
  world::Rect area_;
  double px_per_m_;
  cv::Mat image_;
};

}  // namespace thicket::render
