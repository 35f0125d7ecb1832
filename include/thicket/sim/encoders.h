// Quadrature wheel encoders on the four wheels of the rover (the paper's rover: 1633 counts
// per wheel revolution). A count is an edge crossed: counts = floor(turns * counts_per_rev)
// of the wheel's angle since reset, so the fractional part of a count is kept between
// readings and many small rotations add up to exactly the counts of their sum (no drift).
// Turning backwards counts down.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "thicket/core/sensor_data.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct EncoderOptions {
  int counts_per_rev = 1633;    // counts per wheel revolution
  double wheel_radius_m = 0.1;  // nominal wheel radius used to turn counts into distance
  double rate_hz = 50.0;        // reading rate (the caller samples at this rate)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, EncoderOptions& opts);

// Wheel order everywhere: front left, front right, rear left, rear right.
using WheelAngles = std::array<double, 4>;

class WheelEncoders {
 public:
  explicit WheelEncoders(const EncoderOptions& opts);

  // Makes the current wheel angles the zero of the counts.
  void reset(const WheelAngles& wheel_angles_rad);
  // Cumulative counts for the wheels' cumulative angles.
  core::EncoderReading measure(const WheelAngles& wheel_angles_rad, core::Seconds t_s) const;

  // Ground distance of one count for a wheel of the nominal radius.
  double distance_per_count_m() const;
  double period_s() const { return 1.0 / opts_.rate_hz; }
  const EncoderOptions& options() const { return opts_; }

 private:
  const EncoderOptions opts_;
  WheelAngles zero_rad_{0, 0, 0, 0};
};

}  // namespace thicket::sim
