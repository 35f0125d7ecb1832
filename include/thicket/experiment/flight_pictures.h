// Pictures of a flight: the overhead map of the whole path, a snapshot of one replan, and a
// sheet of depth prediction examples (image, truth, nominal, near, far).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "thicket/sim/flight_loop.h"
#include "thicket/world/forest.h"

namespace thicket::experiment {

// A replan as drawn from above: the forest around the vehicle, the memory's points, the fan
// coloured by collision and the chosen trajectory.
struct Snapshot {
  bool taken = false;
  core::Pose T_world_body = core::Pose::Identity();
  std::vector<std::vector<core::Vec3>> fan;  // world frame
  std::vector<bool> in_collision;
  int best = -1;
  std::vector<core::Vec3> points;
};

cv::Mat draw_snapshot(const world::Forest& forest, const Snapshot& s);

// The path (true poses) over `forest`, resets and new crossings not joined, interventions
// crossed out.
cv::Mat draw_overhead(const world::Forest& forest, const world::Rect& box,
                      const sim::FlightResult& result);

// The area under the path, with a margin.
world::Rect path_box(const sim::FlightResult& result, double margin_m);

struct DepthExample {
  cv::Mat image_bgr;                          // the front camera's frame
  cv::Mat truth_m, nominal_m, near_m, far_m;  // per patch (rows x cols of the grid)
  double distance_m = 0;                      // flown when it was taken
};

// One row per example: image, truth, nominal, near, far, colour-mapped to [0, max_m].
cv::Mat draw_depth_examples(const std::vector<DepthExample>& examples, double max_m);

}  // namespace thicket::experiment
