#include "thicket/core/timestamp.h"

#include <gtest/gtest.h>

namespace thicket::core {
namespace {

TEST(Timestamp, RoundTripsThroughWholeNanoseconds) {
  EXPECT_EQ(to_nanoseconds(1.5), 1500000000);
  EXPECT_EQ(to_nanoseconds(0.1 + 4e-10), 100000000);
  EXPECT_EQ(to_nanoseconds(-0.25), -250000000);
  EXPECT_EQ(from_nanoseconds(-250000000), -0.25);
  // A time sent as (sec, nsec) and read back is canonical, and canonical times are fixed points.
  for (double t : {0.0, 0.02, 0.1, 3.14159265358979, 123.456789012, 86399.999999999}) {
    const double c = canonical_time(t);
    EXPECT_NEAR(c, t, 0.5e-9 + 1e-12);
    EXPECT_EQ(canonical_time(c), c) << t;
    EXPECT_EQ(to_nanoseconds(c), to_nanoseconds(t));
  }
  // The split into seconds and nanoseconds of ros::Time::toSec.
  EXPECT_EQ(from_nanoseconds(12000000345), 12.0 + 1e-9 * 345.0);
}

}  // namespace
}  // namespace thicket::core
