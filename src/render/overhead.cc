#include "thicket/render/overhead.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>

#include "thicket/core/errors.h"

namespace thicket::render {
namespace {
constexpr double kMaxPxPerM = 1000;  // 1 mm a pixel
constexpr int kMaxSidePx = 20000;    // 1.2 GB of BGR at most
}  // namespace

OverheadMap::OverheadMap(const world::Forest& forest, const world::Rect& area,
                         const OverheadOptions& opts)
    : area_(area) {
  const double w = std::max(1.0, area.max_x - area.min_x),
               h = std::max(1.0, area.max_y - area.min_y);
  if (!(opts.px_per_m >= 0 && opts.px_per_m <= kMaxPxPerM)) {
    std::ostringstream v;
    v << opts.px_per_m;
    throw core::InputError("px_per_m = " + v.str() + ": must be 0 (fit) or in (0, " +
                           std::to_string(static_cast<int>(kMaxPxPerM)) + "] px/m");
  }
  px_per_m_ = opts.px_per_m > 0 ? opts.px_per_m : opts.max_side_px / std::max(w, h);
  if (!(std::max(w, h) * px_per_m_ <= kMaxSidePx)) {
    throw core::InputError("px_per_m = " + std::to_string(px_per_m_) + ": the " +
                           std::to_string(w) + " x " + std::to_string(h) +
                           " m area would be more than " + std::to_string(kMaxSidePx) +
                           " px a side; give a smaller scale");
  }
  const int margin = 40;
  image_ =
      cv::Mat(static_cast<int>(h * px_per_m_) + 2 * margin,
              static_cast<int>(w * px_per_m_) + 2 * margin, CV_8UC3, cv::Scalar(222, 232, 228));
  area_ = {area.min_x - margin / px_per_m_, area.min_y - margin / px_per_m_,
           area.max_x + margin / px_per_m_, area.max_y + margin / px_per_m_};
  // Grid: 1 m where that is legible, else 10 m.
  const double grid_m = px_per_m_ >= 20 ? 1.0 : 10.0;
  if (grid_m * px_per_m_ >= 8) {
    for (double x = std::ceil(area_.min_x / grid_m) * grid_m; x <= area_.max_x; x += grid_m)
      cv::line(image_, to_px({x, area_.min_y}), to_px({x, area_.max_y}), cv::Scalar(210, 220, 215),
               1);
    for (double y = std::ceil(area_.min_y / grid_m) * grid_m; y <= area_.max_y; y += grid_m)
      cv::line(image_, to_px({area_.min_x, y}), to_px({area_.max_x, y}), cv::Scalar(210, 220, 215),
               1);
  }
  cv::Mat layer = image_.clone();
  for (const auto& prim : forest.primitives()) {
    if (prim.shape != world::Primitive::Shape::kSphere || (prim.crown && !opts.show_crowns))
      continue;
    const auto& s = prim.sphere;
    const cv::Scalar color = prim.crown ? cv::Scalar(120, 190, 120) : cv::Scalar(60, 150, 60);
    cv::circle(layer, to_px(s.center.head<2>()),
               std::max(1, static_cast<int>(s.radius_m * px_per_m_)), color, cv::FILLED,
               cv::LINE_AA);
  }
  cv::addWeighted(layer, 0.45, image_, 0.55, 0, image_);
  for (const auto& prim : forest.primitives()) {
    if (prim.kind != world::ObstacleKind::kBranch) continue;
    cv::line(image_, to_px(prim.cylinder.a.head<2>()), to_px(prim.cylinder.b.head<2>()),
             cv::Scalar(60, 110, 170), 1, cv::LINE_AA);
  }
  for (const auto& tree : forest.trees()) {
    cv::circle(image_, to_px(tree.stem.xy_m),
               std::max(1, static_cast<int>(std::lround(0.5 * tree.stem.dbh_m * px_per_m_))),
               cv::Scalar(30, 60, 110), cv::FILLED, cv::LINE_AA);
  }
  // Scale bar: a round length near a fifth of the width.
  const double target = 0.2 * (area_.max_x - area_.min_x);
  double bar = 1;
  for (double c : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0})
    if (c <= target) bar = c;
  const cv::Point p0(20, image_.rows - 15);
  const cv::Point p1(20 + static_cast<int>(bar * px_per_m_), image_.rows - 15);
  cv::line(image_, p0, p1, cv::Scalar(0, 0, 0), 3);
  cv::putText(image_, std::to_string(static_cast<int>(bar)) + " m", p0 + cv::Point(0, -8),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  // Axes: x forward (right), y left (up).
  const cv::Point o(image_.cols - 70, image_.rows - 15);
  cv::arrowedLine(image_, o, o + cv::Point(40, 0), cv::Scalar(0, 0, 200), 2);
  cv::arrowedLine(image_, o, o + cv::Point(0, -40), cv::Scalar(0, 150, 0), 2);
  cv::putText(image_, "x", o + cv::Point(44, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 200), 1);
  cv::putText(image_, "y", o + cv::Point(-4, -44), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 150, 0), 1);
}

cv::Point OverheadMap::to_px(const core::Vec2& p) const {
  return cv::Point(static_cast<int>(std::lround((p.x() - area_.min_x) * px_per_m_)),
                   static_cast<int>(std::lround((area_.max_y - p.y()) * px_per_m_)));
}

}  // namespace thicket::render
