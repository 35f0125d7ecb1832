// Scores of an estimated track against the true one. The relative pose error follows Sturm et
// al., "A benchmark for the evaluation of RGB-D SLAM systems", IROS 2012 (RPE over a fixed
// time window), with the displacement over each window expressed in the heading (yaw-only)
// frame at its start, so that neither the unobservable start heading nor a tilt offset of
// the attitude enters, and divided by the distance travelled in the window (as KITTI's
// odometry benchmark, Geiger et al., CVPR 2012, reports translation error in percent).
#pragma once

#include <vector>

#include "thicket/core/geometry.h"
#include "thicket/core/sensor_data.h"

namespace thicket::odometry {

struct TrackPoint {
  core::Seconds t_s = 0;
  core::Pose T_world_body = core::Pose::Identity();  // truth
  core::Pose T_odom_body = core::Pose::Identity();   // estimate
  core::Vec3 v_world_m_s = core::Vec3::Zero();       // true velocity
  core::Vec3 v_odom_m_s = core::Vec3::Zero();        // estimated velocity
};

struct TrackMetrics {
  double rpe_pct = 0;            // mean over windows of |error| / distance in the window, %
  int rpe_windows = 0;           // windows scored (starting at every point with a full window)
  double drift_pct = 0;          // final position error (start poses aligned) / path length, %
  double path_length_m = 0;      // true path length
  double velocity_rmse_m_s = 0;  // RMS velocity error (heading frames), from the 2nd point
};

// Yaw of a pose's body x axis projected on the ground plane.
double heading_rad(const core::Pose& T);

// `window_s` is the RPE window; windows shorter than min_distance_m of travel are skipped.
// Points must be in time order.
TrackMetrics evaluate_track(const std::vector<TrackPoint>& track, double window_s,
                            double min_distance_m = 0.05);

// The estimate mapped into the world by aligning the first estimated pose with the first true
// one (T_world_odom = T_world_body(0) T_odom_body(0)^-1), as positions.
std::vector<core::Vec3> aligned_estimate(const std::vector<TrackPoint>& track);

}  // namespace thicket::odometry
