#include "thicket/odometry/track_metrics.h"

#include <cmath>

namespace thicket::odometry {

using core::Mat3;
using core::Vec3;

double heading_rad(const core::Pose& T) {
  const Vec3 x = T.linear().col(0);
  return std::atan2(x.y(), x.x());
}

namespace {

Mat3 yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace

std::vector<Vec3> aligned_estimate(const std::vector<TrackPoint>& track) {
  std::vector<Vec3> out;
  if (track.empty()) return out;
  const core::Pose T_world_odom = track.front().T_world_body * track.front().T_odom_body.inverse();
  out.reserve(track.size());
  for (const auto& p : track) out.push_back(T_world_odom * p.T_odom_body.translation());
  return out;
}

TrackMetrics evaluate_track(const std::vector<TrackPoint>& track, double window_s,
                            double min_distance_m) {
  TrackMetrics m;
  const std::size_t n = track.size();
  if (n < 2) return m;
  std::vector<double> along(n, 0.0);  // true distance travelled up to each point
  for (std::size_t i = 1; i < n; ++i) {
    along[i] =
        along[i - 1] +
        (track[i].T_world_body.translation() - track[i - 1].T_world_body.translation()).norm();
  }
  m.path_length_m = along.back();

  double sum_pct = 0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (j < i) j = i;
    while (j < n && track[j].t_s < track[i].t_s + window_s - 1e-9) ++j;
    if (j >= n) break;
    const double dist = along[j] - along[i];
    if (dist < min_distance_m) continue;
    const Vec3 d_true = yaw_rotation(-heading_rad(track[i].T_world_body)) *
                        (track[j].T_world_body.translation() - track[i].T_world_body.translation());
    const Vec3 d_est = yaw_rotation(-heading_rad(track[i].T_odom_body)) *
                       (track[j].T_odom_body.translation() - track[i].T_odom_body.translation());
    sum_pct += 100.0 * (d_est - d_true).norm() / dist;
    ++m.rpe_windows;
  }
  if (m.rpe_windows > 0) m.rpe_pct = sum_pct / m.rpe_windows;

  const std::vector<Vec3> est = aligned_estimate(track);
  if (m.path_length_m > 0) {
    m.drift_pct =
        100.0 * (est.back() - track.back().T_world_body.translation()).norm() / m.path_length_m;
  }
  double ss = 0;  // from the second point: the first frame has no estimate yet
  for (std::size_t i = 1; i < n; ++i) {
    const TrackPoint& p = track[i];
    const Vec3 v_true = yaw_rotation(-heading_rad(p.T_world_body)) * p.v_world_m_s;
    const Vec3 v_est = yaw_rotation(-heading_rad(p.T_odom_body)) * p.v_odom_m_s;
    ss += (v_est - v_true).squaredNorm();
  }
  m.velocity_rmse_m_s = std::sqrt(ss / static_cast<double>(n - 1));
  return m;
}

}  // namespace thicket::odometry
