#include "thicket/sim/encoders.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/geometry.h"

namespace thicket::sim {
namespace {

constexpr double kTwoPi = 2 * core::kPi;

TEST(Encoders, OneWheelTurnIs1633Counts) {
  const WheelEncoders enc(EncoderOptions{});
  const core::EncoderReading r = enc.measure({kTwoPi, -kTwoPi, 0.5 * kTwoPi, 0}, 1.5);
  EXPECT_EQ(r.counts[0], 1633);
  EXPECT_EQ(r.counts[1], -1633);
  EXPECT_EQ(r.counts[2], 816);  // 816.5 counts: half a count is not yet an edge
  EXPECT_EQ(r.counts[3], 0);
  EXPECT_DOUBLE_EQ(r.t_s, 1.5);
}

TEST(Encoders, ManySmallIncrementsSumExactly) {
  // Steps of a tenth of a count each: quantising each step on its own would count nothing.
  const WheelEncoders enc(EncoderOptions{});
  const int steps = 16330 * 3;
  const double step_rad = kTwoPi / 16330;
  double angle = 0;
  std::int64_t prev = 0, sum_of_deltas = 0;
  for (int i = 1; i <= steps; ++i) {
    angle += step_rad;
    const std::int64_t c = enc.measure({angle, angle, angle, angle}, 0).counts[0];
    EXPECT_GE(c - prev, 0);
    EXPECT_LE(c - prev, 1);
    sum_of_deltas += c - prev;
    prev = c;
  }
  // Three turns, give or take the rounding of the summed angle at the last edge.
  EXPECT_NEAR(static_cast<double>(sum_of_deltas), 3 * 1633, 1);
  EXPECT_EQ(sum_of_deltas, static_cast<std::int64_t>(std::floor(angle / kTwoPi * 1633)));
}

TEST(Encoders, ResetAndReversalCountBack) {
  WheelEncoders enc(EncoderOptions{});
  enc.reset({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(enc.measure({1.0, 2.0, 3.0, 4.0}, 0).counts, (std::array<std::int64_t, 4>{0, 0, 0, 0}));
  // Forward 10 turns then back 10 turns returns to zero.
  const auto r = enc.measure({1.0 + 10 * kTwoPi, 2.0, 3.0, 4.0}, 0);
  EXPECT_EQ(r.counts[0], 16330);
  EXPECT_EQ(enc.measure({1.0, 2.0, 3.0, 4.0}, 0).counts[0], 0);
  EXPECT_EQ(enc.measure({1.0 - 1e-6, 2.0, 3.0, 4.0}, 0).counts[0], -1);
}

TEST(Encoders, DistancePerCountFromRadius) {
  EncoderOptions o;
  o.wheel_radius_m = 0.125;
  const WheelEncoders enc(o);
  EXPECT_NEAR(enc.distance_per_count_m() * 1633, kTwoPi * 0.125, 1e-12);
}

TEST(Encoders, DescribeRegistersFields) {
  EncoderOptions o;
  core::ConfigSchema s;
  describe(s, "sim.encoders", o);
  EXPECT_EQ(s.entries().size(), 3u);
  EXPECT_NO_THROW(s.validate());
  EXPECT_THROW(s.set("sim.encoders.counts_per_rev=0"), core::ConfigError);
  o.wheel_radius_m = 0;
  EXPECT_THROW(s.validate(), core::ConfigError);
}

}  // namespace
}  // namespace thicket::sim
