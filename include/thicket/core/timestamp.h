// Timestamps in whole nanoseconds, the resolution of ROS headers and most sensor drivers.
// A time sent as (sec, nsec) and read back is canonical_time() of it, so a flight stack fed
// canonical times behaves the same in process and over ROS (thicket/stack/message_inbox.h).
#pragma once

#include <cstdint>

#include "thicket/core/sensor_data.h"

namespace thicket::core {

// Nearest whole nanosecond.
std::int64_t to_nanoseconds(Seconds t_s);
// sec + 1e-9 * nsec (the split of ns into whole seconds and the rest), as ros::Time::toSec.
Seconds from_nanoseconds(std::int64_t ns);
inline Seconds canonical_time(Seconds t_s) { return from_nanoseconds(to_nanoseconds(t_s)); }

}  // namespace thicket::core
