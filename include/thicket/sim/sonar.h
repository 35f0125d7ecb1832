// A downward sonar altimeter (as the MaxBotix range finders on small multirotors): the range
// to the ground along the body's down axis (-z_body), from the body origin.
// Model: the beam is a single ray; only the ground is seen (trees and branches under the
// vehicle are ignored, as the paper's sonar looks at the forest floor between trunks); the
// range gets Gaussian noise; a target nearer than min_range_m reads min_range_m (the sensor's
// dead zone), none within max_range_m (or a beam pointing at or above the horizon) is invalid.
#pragma once

#include <string>

#include "thicket/core/random.h"
#include "thicket/core/sensor_data.h"
#include "thicket/world/ground.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct SonarOptions {
  double rate_hz = 20.0;        // reading rate (the caller samples at this rate)
  double max_range_m = 6.0;     // farther ground gives an invalid reading
  double min_range_m = 0.15;    // dead zone: nearer ground reads this
  double noise_sigma_m = 0.01;  // std dev of the range noise
};

void describe(core::ConfigSchema& schema, const std::string& prefix, SonarOptions& opts);

class Sonar {
 public:
  explicit Sonar(const SonarOptions& opts);

  // Draws one noise sample from `rng` for a valid reading (none for an invalid one).
  core::SonarReading measure(const core::Pose& T_world_body, const world::Ground& ground,
                             core::Rng& rng, core::Seconds t_s) const;

  double period_s() const { return 1.0 / opts_.rate_hz; }
  const SonarOptions& options() const { return opts_; }

 private:
  const SonarOptions opts_;
};

}  // namespace thicket::sim
