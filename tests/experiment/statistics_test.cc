// Confidence intervals of thicket experiment against values from statistics tables (t and
// chi-square tables, e.g. Abramowitz and Stegun 26.7 and 26.4; Garwood's Poisson limits as
// tabulated by Ulm 1990; Wilson's interval as in Brown, Cai, DasGupta 2001).
#include "thicket/experiment/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace thicket::experiment {
namespace {

TEST(ExperimentStats, NormalQuantiles) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(normal_quantile(0.95), 1.644854, 1e-6);
  EXPECT_NEAR(normal_quantile(0.3), -0.524401, 1e-6);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361341, 1e-6);  // the tail branch
  EXPECT_NEAR(normal_quantile(0.2), -normal_quantile(0.8), 1e-14);
}

TEST(ExperimentStats, DistributionsAgainstClosedForms) {
  // chi-square with 2 dof is exponential with mean 2: F(x) = 1 - exp(-x / 2).
  for (double x : {0.1, 1.0, 2.5, 10.0}) {
    EXPECT_NEAR(chi_square_cdf(x, 2.0), 1 - std::exp(-x / 2), 1e-14) << x;
  }
  // t with 1 dof is Cauchy: F(t) = 1/2 + atan(t)/pi.
  EXPECT_NEAR(student_t_cdf(2.0, 1.0), 0.5 + std::atan(2.0) / M_PI, 1e-14);
  // chi-square with 2 dof is exponential with mean 2.
  EXPECT_NEAR(chi_square_cdf(3.0, 2.0), 1 - std::exp(-1.5), 1e-14);
}

TEST(ExperimentStats, StudentTQuantilesFromTheTable) {
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776, 5e-4);  // the brief's t_{0.975, 4}
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764451, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706205, 1e-5);
  EXPECT_NEAR(student_t_quantile(0.95, 2), 2.919986, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.995, 10), 3.169273, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.7764451, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.959966, 1e-5);  // tends to the normal
  for (double p : {0.6, 0.9, 0.999}) {
    EXPECT_NEAR(student_t_cdf(student_t_quantile(p, 7), 7), p, 1e-12) << p;
  }
}

TEST(ExperimentStats, ChiSquareQuantilesFromTheTable) {
  EXPECT_NEAR(chi_square_quantile(0.95, 1), 3.841459, 1e-6);
  EXPECT_NEAR(chi_square_quantile(0.025, 2), 0.050636, 1e-6);
  EXPECT_NEAR(chi_square_quantile(0.975, 2), 7.377759, 1e-6);
  EXPECT_NEAR(chi_square_quantile(0.025, 10), 3.246973, 1e-6);
  EXPECT_NEAR(chi_square_quantile(0.975, 12), 23.336664, 1e-6);
  EXPECT_NEAR(chi_square_quantile(0.99, 100), 135.806723, 1e-5);
  EXPECT_NEAR(chi_square_quantile(0.001, 3), 0.024298, 1e-6);  // far from Wilson-Hilferty
  for (double p : {0.01, 0.5, 0.9}) {
    EXPECT_NEAR(chi_square_cdf(chi_square_quantile(p, 0.7), 0.7), p, 1e-12) << p;
  }
}

TEST(ExperimentStats, MeanWithTheTInterval) {
  // 2, 4, 4, 5, 7: mean 4.4, sd 1.8166, t_{0.975, 4} = 2.7764.
  const Interval m = mean_interval({2, 4, 4, 5, 7});
  EXPECT_DOUBLE_EQ(m.estimate, 4.4);
  EXPECT_NEAR(m.lower, 2.144405, 1e-6);
  EXPECT_NEAR(m.upper, 6.655595, 1e-6);
  const Interval one = mean_interval({3.0});
  EXPECT_DOUBLE_EQ(one.estimate, 3.0);
  EXPECT_TRUE(std::isinf(one.lower) && std::isinf(one.upper));
  EXPECT_TRUE(std::isnan(mean_interval({}).estimate));
  const Interval same = mean_interval({2, 2, 2});
  EXPECT_DOUBLE_EQ(same.lower, 2.0);
  EXPECT_DOUBLE_EQ(same.upper, 2.0);
}

TEST(ExperimentStats, WilsonScoreInterval) {
  const Interval w = wilson_interval(9, 10);
  EXPECT_DOUBLE_EQ(w.estimate, 0.9);
  EXPECT_NEAR(w.lower, 0.5958, 1e-4);
  EXPECT_NEAR(w.upper, 0.9821, 1e-4);
  const Interval all = wilson_interval(20, 20);  // never 1 - 0 wide like the Wald interval
  EXPECT_NEAR(all.lower, 0.838875, 1e-6);
  EXPECT_DOUBLE_EQ(all.upper, 1.0);
  const Interval none = wilson_interval(0, 20);
  EXPECT_DOUBLE_EQ(none.lower, 0.0);
  EXPECT_NEAR(none.upper, 1 - 0.838875, 1e-6);
  const Interval empty = wilson_interval(0, 0);
  EXPECT_TRUE(std::isnan(empty.estimate));
  EXPECT_DOUBLE_EQ(empty.lower, 0.0);
  EXPECT_DOUBLE_EQ(empty.upper, 1.0);
  // Narrower with more trials at the same share.
  const Interval many = wilson_interval(900, 1000);
  EXPECT_GT(many.lower, w.lower);
  EXPECT_LT(many.upper, w.upper);
  EXPECT_THROW(wilson_interval(11, 10), std::invalid_argument);
}

TEST(ExperimentStats, GarwoodPoissonInterval) {
  const Interval zero = poisson_interval(0);
  EXPECT_DOUBLE_EQ(zero.lower, 0.0);
  EXPECT_NEAR(zero.upper, 3.689, 1e-3);  // -ln(0.025)
  EXPECT_NEAR(zero.upper, -std::log(0.025), 1e-12);
  const Interval five = poisson_interval(5);
  EXPECT_NEAR(five.lower, 1.6235, 1e-4);
  EXPECT_NEAR(five.upper, 11.6683, 1e-4);
  const Interval one = poisson_interval(1);  // 0.0253 and 5.5716 in the tables
  EXPECT_NEAR(one.lower, 0.0253, 1e-4);
  EXPECT_NEAR(one.upper, 5.5716, 1e-4);
}

TEST(ExperimentStats, DistanceBetweenInterventions) {
  // 1000 m with 5 interventions: 1000 / 6 m, between 1000 / 11.668 and 1000 / 1.6235.
  const Interval d = distance_between_events(1000, 5);
  EXPECT_DOUBLE_EQ(d.estimate, 1000.0 / 6);
  EXPECT_NEAR(d.lower, 1000 / 11.66833, 1e-3);
  EXPECT_NEAR(d.upper, 1000 / 1.623486, 1e-2);
  EXPECT_GT(d.estimate, d.lower);
  EXPECT_LT(d.estimate, d.upper);
  const Interval clean = distance_between_events(500, 0);  // no failure: no upper bound
  EXPECT_DOUBLE_EQ(clean.estimate, 500.0);
  EXPECT_NEAR(clean.lower, 500 / 3.688879, 1e-3);
  EXPECT_TRUE(std::isinf(clean.upper));
}

// The exact conditional test against R's binom.test: binom.test(2, 7, 0.5) p = 0.453125 (the
// paper-size comparison: 2 against 5 in equal distances), binom.test(0, 10, 0.5) p = 2^-9,
// binom.test(3, 20, 0.25) p = 0.43937 (unequal distances: 1 km against 3 km).
TEST(ExperimentStats, ConditionalBinomialTestOfTwoRates) {
  EXPECT_NEAR(conditional_binomial_p(2, 1000, 5, 1000), 0.453125, 1e-12);
  EXPECT_NEAR(conditional_binomial_p(5, 1000, 2, 1000), 0.453125, 1e-12);
  EXPECT_NEAR(conditional_binomial_p(0, 2000, 10, 2000), 1.0 / 512, 1e-12);
  EXPECT_NEAR(conditional_binomial_p(3, 1000, 17, 3000), 0.4393741, 1e-6);
  EXPECT_EQ(conditional_binomial_p(0, 1000, 0, 1000), 1.0);
  EXPECT_EQ(conditional_binomial_p(4, 1000, 4, 1000), 1.0);
  EXPECT_LT(conditional_binomial_p(2, 10000, 30, 10000), 1e-6);
  EXPECT_THROW(conditional_binomial_p(1, 0, 1, 1000), std::invalid_argument);
}

}  // namespace
}  // namespace thicket::experiment
