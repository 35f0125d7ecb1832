#include "thicket/core/timestamp.h"

#include <cmath>

namespace thicket::core {

std::int64_t to_nanoseconds(Seconds t_s) { return std::llround(t_s * 1e9); }

Seconds from_nanoseconds(std::int64_t ns) {
  std::int64_t sec = ns / 1000000000;
  std::int64_t nsec = ns % 1000000000;
  if (nsec < 0) {
    --sec;
    nsec += 1000000000;
  }
  return static_cast<double>(sec) + 1e-9 * static_cast<double>(nsec);
}

}  // namespace thicket::core
