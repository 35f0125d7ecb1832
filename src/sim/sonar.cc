#include "thicket/sim/sonar.h"

#include <algorithm>

#include "thicket/core/config.h"

namespace thicket::sim {

void describe(core::ConfigSchema& s, const std::string& p, SonarOptions& o) {
  s.add(p + ".rate_hz", &o.rate_hz, "Hz", "reading rate").min(0, true).max(200);
  s.add(p + ".max_range_m", &o.max_range_m, "m", "farther ground gives an invalid reading")
      .min(0, true);
  s.add(p + ".min_range_m", &o.min_range_m, "m", "dead zone: nearer ground reads this value")
      .min(0);
  s.add(p + ".noise_sigma_m", &o.noise_sigma_m, "m", "std dev of the range noise").min(0);
  s.check(p + ".min_range_m", "must be less than max_range_m",
          [&o] { return o.min_range_m < o.max_range_m; });
}

Sonar::Sonar(const SonarOptions& opts) : opts_(opts) {}

core::SonarReading Sonar::measure(const core::Pose& T_world_body, const world::Ground& ground,
                                  core::Rng& rng, core::Seconds t_s) const {
  core::SonarReading out;
  out.t_s = t_s;
  const core::Vec3 down_world = -T_world_body.linear().col(2);
  if (down_world.z() >= 0) return out;  // pointing at or above the horizon
  const core::Ray ray{T_world_body.translation(), down_world.normalized()};
  const auto hit = ground.intersect(ray, opts_.max_range_m);
  if (!hit) return out;
  double range = hit->t;
  if (opts_.noise_sigma_m > 0)
    range += std::normal_distribution<double>(0, opts_.noise_sigma_m)(rng);
  // In single precision, as a sensor_msgs/Range carries it.
  out.range_m = static_cast<float>(std::clamp(range, opts_.min_range_m, opts_.max_range_m));
  out.valid = true;
  return out;
}

}  // namespace thicket::sim
