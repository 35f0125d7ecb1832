#include "thicket/experiment/flight_pictures.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "thicket/core/image_io.h"
#include "thicket/render/overhead.h"

namespace thicket::experiment {

cv::Mat draw_snapshot(const world::Forest& forest, const Snapshot& s) {
  const core::Vec3 p = s.T_world_body.translation();
  const world::Rect area{p.x() - 4, p.y() - 8, p.x() + 12, p.y() + 8};
  render::OverheadOptions oo;
  oo.px_per_m = 50;
  oo.show_crowns = false;
  render::OverheadMap map(forest, area, oo);
  cv::Mat& img = map.image();
  for (const auto& q : s.points) cv::circle(img, map.to_px(q.head<2>()), 2, {40, 40, 230}, -1);
  for (std::size_t i = 0; i < s.fan.size(); ++i) {
    const bool best = static_cast<int>(i) == s.best;
    const cv::Scalar colour = best                ? cv::Scalar(30, 200, 30)
                              : s.in_collision[i] ? cv::Scalar(60, 60, 200)
                                                  : cv::Scalar(200, 160, 60);
    for (std::size_t j = 1; j < s.fan[i].size(); ++j) {
      cv::line(img, map.to_px(s.fan[i][j - 1].head<2>()), map.to_px(s.fan[i][j].head<2>()), colour,
               best ? 3 : 1, cv::LINE_AA);
    }
  }
  cv::circle(img, map.to_px(p.head<2>()), 6, {0, 0, 0}, 2, cv::LINE_AA);
  return img;
}

world::Rect path_box(const sim::FlightResult& result, double margin_m) {
  world::Rect box{1e18, 1e18, -1e18, -1e18};
  for (const auto& p : result.trajectory) {
    const core::Vec3 q = p.T_world_body.translation();
    box = {std::min(box.min_x, q.x()), std::min(box.min_y, q.y()), std::max(box.max_x, q.x()),
           std::max(box.max_y, q.y())};
  }
  if (result.trajectory.empty()) box = {0, 0, 0, 0};
  return {box.min_x - margin_m, box.min_y - margin_m, box.max_x + margin_m, box.max_y + margin_m};
}

cv::Mat draw_overhead(const world::Forest& forest, const world::Rect& box,
                      const sim::FlightResult& result) {
  render::OverheadOptions oo;
  oo.max_side_px = 4000;
  oo.show_crowns = false;
  render::OverheadMap map(forest, box, oo);
  cv::Mat& img = map.image();
  for (std::size_t k = 1; k < result.trajectory.size(); ++k) {
    const core::Vec3 a0 = result.trajectory[k - 1].T_world_body.translation();
    const core::Vec3 a1 = result.trajectory[k].T_world_body.translation();
    if ((a1 - a0).head<2>().norm() > 2.0) continue;  // a reset or a new crossing
    cv::line(img, map.to_px(a0.head<2>()), map.to_px(a1.head<2>()), {200, 60, 20}, 2, cv::LINE_AA);
  }
  for (const auto& iv : result.interventions) {
    cv::drawMarker(img, map.to_px(iv.p_world.head<2>()), {0, 0, 230}, cv::MARKER_TILTED_CROSS, 14,
                   3);
  }
  return img;
}

cv::Mat draw_depth_examples(const std::vector<DepthExample>& examples, double max_m) {
  const char* titles[] = {"image", "truth", "nominal", "near", "far"};
  std::vector<cv::Mat> rows;
  for (const auto& e : examples) {
    const cv::Size size = e.image_bgr.size();
    std::vector<cv::Mat> cells{e.image_bgr.clone()};
    for (const cv::Mat* m : {&e.truth_m, &e.nominal_m, &e.near_m, &e.far_m}) {
      cv::Mat full;
      if (m->empty()) {
        full = cv::Mat(size, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
      } else {
        cv::resize(*m, full, size, 0, 0, cv::INTER_NEAREST);
      }
      cells.push_back(core::colorize_depth(full, max_m));
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      std::string label = titles[i];
      if (i == 0) label += " @ " + std::to_string(static_cast<int>(e.distance_m)) + " m";
      if (i == 1) label += " (red 0 m, blue " + std::to_string(static_cast<int>(max_m)) + " m)";
      cv::putText(cells[i], label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 3,
                  cv::LINE_AA);
      cv::putText(cells[i], label, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1,
                  cv::LINE_AA);
      cv::copyMakeBorder(cells[i], cells[i], 2, 2, 2, 2, cv::BORDER_CONSTANT, {255, 255, 255});
    }
    cv::Mat row;
    cv::hconcat(cells, row);
    rows.push_back(row);
  }
  cv::Mat sheet;
  if (!rows.empty()) cv::vconcat(rows, sheet);
  return sheet;
}

}  // namespace thicket::experiment
