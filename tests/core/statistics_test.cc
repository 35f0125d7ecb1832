#include "thicket/core/statistics.h"

#include <gtest/gtest.h>

namespace thicket::core {
namespace {

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({7}), 7);
  EXPECT_DOUBLE_EQ(median({}), 0);
}

TEST(Statistics, QuantileIsNearestRankRoundingHalvesUp) {
  const std::vector<double> v{10, 0, 40, 30, 20};  // sorted: 0 10 20 30 40
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 40);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 20);
  EXPECT_DOUBLE_EQ(quantile(v, 0.3), 10);            // rank 1.2 -> 1
  EXPECT_DOUBLE_EQ(quantile(v, 0.375), 20);          // rank 1.5 -> 2
  EXPECT_DOUBLE_EQ(quantile(v, 2.0), 40);            // clamped
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.5), 3);  // upper middle
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0);
}

}  // namespace
}  // namespace thicket::core
