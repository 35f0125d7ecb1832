// Sensor readings as a real vehicle gives them: the only inputs the flight stack sees.
#pragma once

#include <array>
#include <cstdint>

#include "thicket/core/geometry.h"

namespace thicket::core {

// Time is seconds as double everywhere (`_s` suffix).
using Seconds = double;

struct ImuSample {
  Seconds t_s = 0;
  Vec3 gyro_rad_s = Vec3::Zero();  // angular rate in the body frame
  Vec3 accel_m_s2 = Vec3::Zero();  // specific force in the body frame (gravity included)
};

struct SonarReading {
  Seconds t_s = 0;
  double range_m = 0;  // along the body's down axis
  bool valid = false;  // false: nothing within the maximum range
};

// Cumulative counts of the four wheels: front left, front right, rear left, rear right.
struct EncoderReading {
  Seconds t_s = 0;
  std::array<std::int64_t, 4> counts{0, 0, 0, 0};
};

}  // namespace thicket::core
