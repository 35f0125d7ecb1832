#include "thicket/planning/trajectory.h"

#include <algorithm>
#include <cmath>

namespace thicket::planning {

namespace {

// Index of the last sample with s_m <= s (0 when s is before the first).
std::size_t sample_before(const std::vector<TrajectorySample>& samples, double s_m) {
  auto it = std::upper_bound(samples.begin(), samples.end(), s_m,
                             [](double s, const TrajectorySample& q) { return s < q.s_m; });
  return it == samples.begin() ? 0 : static_cast<std::size_t>(it - samples.begin()) - 1;
}

}  // namespace

core::Vec3 Trajectory::position_at(double s_m) const {
  if (samples.empty()) return core::Vec3::Zero();
  if (s_m <= samples.front().s_m) return samples.front().p;
  if (s_m >= samples.back().s_m) return samples.back().p;
  const std::size_t i = sample_before(samples, s_m);
  const TrajectorySample& a = samples[i];
  const TrajectorySample& b = samples[std::min(i + 1, samples.size() - 1)];
  const double span = b.s_m - a.s_m;
  const double f = span > 0 ? (s_m - a.s_m) / span : 0.0;
  return a.p + f * (b.p - a.p);
}

double Trajectory::yaw_at(double s_m) const {
  if (samples.empty()) return 0.0;
  return samples[sample_before(samples, s_m)].yaw_rad;
}

std::vector<core::Vec3> Trajectory::resample(double step_m) const {
  const double length = length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(length / std::max(step_m, 1e-6) - 1e-9)));
  std::vector<core::Vec3> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) out.push_back(position_at(length * i / n));
  return out;
}

double yaw_of(const core::Pose& T_local_body) {
  const core::Vec3 x = T_local_body.linear().col(0);
  return std::atan2(x.y(), x.x());
}

core::Pose yaw_aligned(const core::Pose& T_local_body) {
  core::Pose T = core::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_of(T_local_body), core::Vec3::UnitZ()).toRotationMatrix();
  T.translation() = T_local_body.translation();
  return T;
}

double wrap_angle(double a_rad) {
  a_rad = std::remainder(a_rad, 2.0 * core::kPi);
  return a_rad <= -core::kPi ? a_rad + 2.0 * core::kPi : a_rad;
}

}  // namespace thicket::planning
