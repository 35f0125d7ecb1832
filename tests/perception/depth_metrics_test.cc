#include "thicket/perception/depth_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

TEST(DepthMetrics, HandComputedCase) {
  Eigen::VectorXf truth(4), pred(4);
  truth << 2, 4, 10, 20;
  pred << 4, 4, 12, 20;  // the 2 m patch is predicted at twice its depth: a near miss
  const DepthMetrics m = depth_metrics(pred, truth);
  EXPECT_EQ(m.count, 4);
  EXPECT_NEAR(m.rmse_m, std::sqrt((4.0 + 0 + 4.0 + 0) / 4), 1e-6);
  EXPECT_NEAR(m.abs_rel, (1.0 + 0 + 0.2 + 0) / 4, 1e-6);
  EXPECT_NEAR(m.log10, (std::log10(2.0) + std::log10(1.2)) / 4, 1e-6);
  EXPECT_NEAR(m.delta_1_25, 0.75, 1e-9);
  EXPECT_EQ(m.near_count, 2);                // 2 m and 4 m
  EXPECT_NEAR(m.near_miss_rate, 0.5, 1e-9);  // 4 > 1.5 * 2; 4 = 1 * 4 is no miss
  ASSERT_EQ(m.per_bin.size(), 6u);           // 5 m bins to 30 m
  EXPECT_EQ(m.per_bin[0].count, 2);
  EXPECT_NEAR(m.per_bin[0].mean_error_m, 1.0, 1e-6);
  EXPECT_EQ(m.per_bin[2].count, 1);  // 10 m
  EXPECT_EQ(m.per_bin[4].count, 1);  // 20 m
}

TEST(DepthMetrics, RejectsBadInput) {
  Eigen::VectorXf a(2), b(3);
  a << 1, 2;
  b << 1, 2, 3;
  EXPECT_THROW(depth_metrics(a, b), core::InputError);
  Eigen::VectorXf z(2);
  z << 0, 2;
  EXPECT_THROW(depth_metrics(z, a), core::InputError);
}

}  // namespace
}  // namespace thicket::perception
