#include "thicket/sim/encoders.h"

#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/geometry.h"

namespace thicket::sim {

void describe(core::ConfigSchema& s, const std::string& p, EncoderOptions& o) {
  s.add(p + ".counts_per_rev", &o.counts_per_rev, "counts", "counts per wheel revolution").min(1);
  s.add(p + ".wheel_radius_m", &o.wheel_radius_m, "m",
        "nominal wheel radius used to turn counts into distance")
      .min(0, true);
  s.add(p + ".rate_hz", &o.rate_hz, "Hz", "reading rate").min(0, true).max(1000);
}

WheelEncoders::WheelEncoders(const EncoderOptions& opts) : opts_(opts) {}

void WheelEncoders::reset(const WheelAngles& wheel_angles_rad) { zero_rad_ = wheel_angles_rad; }

core::EncoderReading WheelEncoders::measure(const WheelAngles& wheel_angles_rad,
                                            core::Seconds t_s) const {
  core::EncoderReading out;
  out.t_s = t_s;
  for (std::size_t i = 0; i < 4; ++i) {
    const double turns = (wheel_angles_rad[i] - zero_rad_[i]) / (2 * core::kPi);
    out.counts[i] = static_cast<std::int64_t>(std::floor(turns * opts_.counts_per_rev));
  }
  return out;
}

double WheelEncoders::distance_per_count_m() const {
  return 2 * core::kPi * opts_.wheel_radius_m / opts_.counts_per_rev;
}

}  // namespace thicket::sim
