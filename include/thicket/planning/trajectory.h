// One trajectory of the receding-horizon library (Dey, Shankar, Zeng et al., "Vision and
// Learning for Deliberative Monocular Cluttered Flight", sec. "Planning and Control"): a path
// sampled along its arc length in the yaw-aligned body frame of its start (x forward, y left,
// z up; it starts at the origin heading along +x), with the controls that rolled it out.
#pragma once

#include <vector>

#include "thicket/core/geometry.h"

namespace thicket::planning {

struct TrajectorySample {
  core::Vec3 p = core::Vec3::Zero();  // position (m) in the start frame
  double yaw_rad = 0;                 // heading of the path tangent about z
  double s_m = 0;                     // arc length from the start (horizontal, m)
};

struct Trajectory {
  std::vector<TrajectorySample> samples;  // at increasing s_m, first at the origin
  std::vector<double> turn_rates_rad_s;   // one per segment (empty for a hand-made path)
  double climb_rate_m_s = 0;              // constant over the whole path (3-D libraries)
  int candidate = -1;                     // index in the full candidate set, -1 if none

  double length_m() const { return samples.empty() ? 0.0 : samples.back().s_m; }
  // Position at arc length s (clamped to [0, length]), linear between samples.
  core::Vec3 position_at(double s_m) const;
  // Heading at arc length s (clamped), that of the sample at or before s.
  double yaw_at(double s_m) const;
  // Points every step_m of arc length, first and last included (at least two).
  std::vector<core::Vec3> resample(double step_m) const;
};

// The yaw-aligned frame of a body pose: same position, heading = yaw of body x; roll and pitch
// removed. Trajectories are placed at a pose through this frame.
core::Pose yaw_aligned(const core::Pose& T_local_body);
// Yaw (rad) of body x projected on the xy plane.
double yaw_of(const core::Pose& T_local_body);
// Angle wrapped to (-pi, pi].
double wrap_angle(double a_rad);

}  // namespace thicket::planning
