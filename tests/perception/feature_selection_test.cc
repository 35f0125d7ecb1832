#include "thicket/perception/feature_selection.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

struct Data {
  RowMatrixXf x;
  Eigen::VectorXf y;
  std::vector<GroupSlice> groups;
};

std::vector<GroupSlice> slices(const std::vector<std::pair<std::string, int>>& dims) {
  std::vector<GroupSlice> out;
  int offset = 0;
  for (const auto& [name, d] : dims) {
    out.push_back({name, offset, d});
    offset += d;
  }
  return out;
}

// Three groups: "cheap" (2 dims) carries most of the signal, "costly" (3 dims) is a noisy copy
// of "cheap" plus a noisy copy of c0, "other" (2 dims) carries the independent part c0.
// y = a0 + 0.5 a1 + 0.7 c0 + 0.1 e: cheap explains 1.25 / 1.75, other 0.49 / 1.75, costly
// alone more than cheap ((1.25 + 0.245) / 1.75), so a rule blind to cost would take it first;
// with cheap and other in, costly adds nothing.
Data redundant_problem(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Data d;
  d.groups = slices({{"cheap", 2}, {"costly", 3}, {"other", 2}});
  d.x.resize(n, 7);
  d.y.resize(n);
  for (int i = 0; i < n; ++i) {
    const double a0 = g(rng), a1 = g(rng), c0 = g(rng), c1 = g(rng);
    // Means and scales differ per column: the selection must not depend on them.
    d.x.row(i) << static_cast<float>(5 + 2 * a0), static_cast<float>(-1 + 0.3 * a1),
        static_cast<float>(a0 + 0.01 * g(rng)), static_cast<float>(10 * (a1 + 0.01 * g(rng))),
        static_cast<float>(c0 + g(rng)), static_cast<float>(c0), static_cast<float>(3 * c1);
    d.y[i] = static_cast<float>(a0 + 0.5 * a1 + 0.7 * c0 + 0.1 * g(rng));
  }
  return d;
}

std::vector<std::string> names(const std::vector<SelectionStep>& s) {
  std::vector<std::string> out;
  for (const auto& step : s) out.push_back(step.name);
  return out;
}

TEST(FeatureSelection, CheapInformativeGroupComesBeforeCostlyRedundantOne) {
  const Data d = redundant_problem(20000, 3);
  const WhitenedGroups w(group_moments(d.x, d.y, d.groups));
  const std::vector<double> costs{1.0, 10.0, 3.0};
  for (const auto method :
       {SelectionMethod::kForwardRegression, SelectionMethod::kOrthogonalMatchingPursuit}) {
    const auto seq = greedy_sequence(w, costs, method);
    EXPECT_EQ(names(seq), (std::vector<std::string>{"cheap", "other", "costly"}))
        << to_string(method);
    ASSERT_EQ(seq.size(), 3u);
    EXPECT_DOUBLE_EQ(seq[0].cumulative_ms, 1.0);
    EXPECT_DOUBLE_EQ(seq[1].cumulative_ms, 4.0);
    EXPECT_DOUBLE_EQ(seq[2].cumulative_ms, 14.0);
    EXPECT_NEAR(seq[0].explained_variance, 1.25 / 1.75, 0.02);
    EXPECT_NEAR(seq[1].explained_variance, 1.74 / 1.75, 0.01);
    // The redundant group adds (almost) nothing once the cheap one is in.
    EXPECT_LT(seq[2].explained_variance - seq[1].explained_variance, 1e-3);
    EXPECT_LT(seq[2].criterion, 1e-3);
  }
  EXPECT_GT(w.explained_variance({1}), w.explained_variance({0}) + 0.1);
}

TEST(FeatureSelection, FrAndOmpAgreeOnAClearCaseAndOmpProxyMatchesFrGainWhenOrthogonal) {
  const Data d = redundant_problem(20000, 8);
  const WhitenedGroups w(group_moments(d.x, d.y, d.groups));
  const std::vector<double> costs{1.0, 10.0, 3.0};
  const auto fr = greedy_sequence(w, costs, SelectionMethod::kForwardRegression);
  const auto omp = greedy_sequence(w, costs, SelectionMethod::kOrthogonalMatchingPursuit);
  EXPECT_EQ(names(fr), names(omp));
  for (std::size_t i = 0; i < fr.size(); ++i) {
    EXPECT_NEAR(fr[i].explained_variance, omp[i].explained_variance, 1e-12);
  }
  // From the empty set, each whitened group's |r_g|^2 is its own explained variance (up to the
  // ridge), which is FR's gain.
  const Eigen::VectorXd proxy = w.residual_correlation({});
  for (int g = 0; g < 3; ++g) EXPECT_NEAR(proxy[g], w.explained_variance({g}), 2e-3) << g;
  // "other" is independent of "cheap": after "cheap" its proxy is still its FR gain.
  const Eigen::VectorXd after = w.residual_correlation({0});
  EXPECT_EQ(after[0], 0.0);
  EXPECT_NEAR(after[2], w.explained_variance({0, 2}) - w.explained_variance({0}), 5e-3);
  // "costly" is mostly explained away by "cheap": its proxy falls from 0.85 to the share of
  // c0 it carries (0.245 / 1.75 = 0.14), and to about 0 once "other" is in too.
  EXPECT_NEAR(proxy[1], 1.495 / 1.75, 0.02);
  EXPECT_NEAR(after[1], 0.245 / 1.75, 0.02);
  EXPECT_LT(w.residual_correlation({0, 2})[1], 1e-3);
}

// R^2 of ordinary least squares with an intercept on the columns of `mask`, by QR on the rows.
double brute_force_r2(const Data& d, std::uint32_t mask) {
  std::vector<int> cols;
  for (std::size_t g = 0; g < d.groups.size(); ++g) {
    if (!(mask & (1u << g))) continue;
    for (int j = 0; j < d.groups[g].dims; ++j) cols.push_back(d.groups[g].offset + j);
  }
  Eigen::MatrixXd a(d.x.rows(), static_cast<Eigen::Index>(cols.size()) + 1);
  a.col(0).setOnes();
  for (std::size_t j = 0; j < cols.size(); ++j) {
    a.col(static_cast<Eigen::Index>(j) + 1) = d.x.col(cols[j]).cast<double>();
  }
  const Eigen::VectorXd y = d.y.cast<double>();
  const Eigen::VectorXd w = a.colPivHouseholderQr().solve(y);
  const double rss = (y - a * w).squaredNorm();
  const double tss = (y.array() - y.mean()).matrix().squaredNorm();
  return 1.0 - rss / tss;
}

TEST(FeatureSelection, ExactBestSubsetMatchesBruteForceLeastSquares) {
  // Four groups with overlapping information and arbitrary costs.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  Data d;
  d.groups = slices({{"a", 2}, {"b", 1}, {"c", 3}, {"d", 2}});
  const int n = 3000;
  d.x.resize(n, 8);
  d.y.resize(n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd u(4);
    for (int k = 0; k < 4; ++k) u[k] = g(rng);
    d.x.row(i) << static_cast<float>(u[0] + 0.3 * g(rng)), static_cast<float>(u[1]),
        static_cast<float>(u[0] + u[2]), static_cast<float>(u[2] + 0.5 * g(rng)),
        static_cast<float>(u[1] - u[3] + 0.2 * g(rng)), static_cast<float>(g(rng)),
        static_cast<float>(u[3]), static_cast<float>(u[3] * 0.5 + g(rng));
    d.y[i] = static_cast<float>(u[0] - 0.8 * u[1] + 0.6 * u[2] + 0.4 * u[3] + 0.5 * g(rng));
  }
  const std::vector<double> costs{4.0, 1.5, 6.0, 2.5};
  SelectionOptions opts;
  opts.ridge = 1e-9;  // ordinary least squares up to rounding
  const WhitenedGroups w(group_moments(d.x, d.y, d.groups), opts);
  const auto subsets = all_subsets(w, costs);
  ASSERT_EQ(subsets.size(), 15u);
  std::vector<double> r2(16, 0.0);
  for (const auto& s : subsets) {
    r2[s.mask] = brute_force_r2(d, s.mask);
    EXPECT_NEAR(s.explained_variance, r2[s.mask], 1e-5) << "mask " << s.mask;
  }
  const auto seq = greedy_sequence(w, costs, SelectionMethod::kForwardRegression);
  const auto cmp = compare_with_best(seq, subsets);
  for (const auto& c : cmp) {
    // Brute force: the best R^2 over the subsets whose summed cost fits.
    double best = 0.0;
    std::uint32_t best_mask = 0;
    for (std::uint32_t m = 1; m < 16; ++m) {
      double cost = 0.0;
      for (int k = 0; k < 4; ++k) cost += (m & (1u << k)) ? costs[static_cast<std::size_t>(k)] : 0;
      if (cost <= c.budget_ms + 1e-9 && r2[m] > best) {
        best = r2[m];
        best_mask = m;
      }
    }
    EXPECT_EQ(c.best_mask, best_mask) << "budget " << c.budget_ms;
    EXPECT_NEAR(c.best_explained_variance, best, 1e-5);
    EXPECT_LE(c.ratio, 1.0 + 1e-9);
    EXPECT_GT(c.ratio, 0.0);
  }
  // Budgets: every distinct subset cost from the cheapest group (1.5) to all (14).
  EXPECT_DOUBLE_EQ(cmp.front().budget_ms, 1.5);
  EXPECT_DOUBLE_EQ(cmp.back().budget_ms, 14.0);
  EXPECT_NEAR(cmp.back().ratio, 1.0, 1e-12);
}

TEST(FeatureSelection, RatioIsOneWhereGreedyIsOptimalAndBelowWhereItIsNot) {
  // Where greedy is optimal at every budget: the redundant problem (cheap, other, costly).
  {
    const Data d = redundant_problem(20000, 5);
    const WhitenedGroups w(group_moments(d.x, d.y, d.groups));
    const std::vector<double> costs{1.0, 10.0, 3.0};
    const auto seq = greedy_sequence(w, costs, SelectionMethod::kOrthogonalMatchingPursuit);
    const auto cmp = compare_with_best(seq, all_subsets(w, costs));
    std::vector<double> budgets;
    for (const auto& c : cmp) {
      budgets.push_back(c.budget_ms);
      // Below 10 ms only cheap and other fit, and greedy holds the best of them exactly; above,
      // costly + other may beat cheap + other by a fit to sampling noise.
      EXPECT_NEAR(c.ratio, 1.0, c.budget_ms < 10 ? 1e-12 : 1e-3) << "budget " << c.budget_ms;
    }
    EXPECT_EQ(budgets, (std::vector<double>{1, 3, 4, 10, 11, 13, 14}));
  }
  // A knapsack trap: independent groups, a explains 0.3 for 1 ms, b explains 0.5 for 2 ms.
  // Greedy takes a first (0.3/ms > 0.25/ms); at 2 ms the best is b alone: ratio 0.3 / 0.5.
  GroupMoments m;
  m.groups = slices({{"a", 1}, {"b", 1}});
  m.covariance = Eigen::MatrixXd::Identity(2, 2);
  m.cross = Eigen::Vector2d(std::sqrt(0.3), std::sqrt(0.5));
  m.target_variance = 1.0;
  m.rows = 100;
  SelectionOptions opts;
  opts.ridge = 1e-9;
  const WhitenedGroups w(m, opts);
  const std::vector<double> costs{1.0, 2.0};
  for (const auto method :
       {SelectionMethod::kForwardRegression, SelectionMethod::kOrthogonalMatchingPursuit}) {
    const auto seq = greedy_sequence(w, costs, method);
    EXPECT_EQ(names(seq), (std::vector<std::string>{"a", "b"}));
    const auto cmp = compare_with_best(seq, all_subsets(w, costs));
    ASSERT_EQ(cmp.size(), 3u);  // budgets 1, 2, 3
    EXPECT_NEAR(cmp[0].ratio, 1.0, 1e-6);
    EXPECT_EQ(cmp[1].best_mask, 2u);
    EXPECT_EQ(cmp[1].greedy_prefix, 1);
    EXPECT_NEAR(cmp[1].ratio, 0.6, 1e-6);
    EXPECT_NEAR(cmp[2].ratio, 1.0, 1e-6);
    EXPECT_NEAR(cmp[2].best_explained_variance, 0.8, 1e-6);
  }
}

TEST(FeatureSelection, WhiteningMakesTheSelectionBlindToMixingWithinAGroup) {
  Data d = redundant_problem(5000, 2);
  const WhitenedGroups w(group_moments(d.x, d.y, d.groups));
  // Mix the columns of "costly" by an invertible matrix: the groups span the same space.
  Eigen::Matrix3f mix;
  mix << 1, 2, 0, 0, 1, 3, -1, 0, 1;
  Data mixed = d;
  mixed.x.middleCols(2, 3) = d.x.middleCols(2, 3) * mix;
  SelectionOptions tiny;
  tiny.ridge = 1e-9;
  const WhitenedGroups a(group_moments(d.x, d.y, d.groups), tiny);
  const WhitenedGroups b(group_moments(mixed.x, mixed.y, mixed.groups), tiny);
  for (std::uint32_t mask = 1; mask < 8; ++mask) {
    EXPECT_NEAR(a.explained_variance_of_mask(mask), b.explained_variance_of_mask(mask), 1e-5)
        << mask;
  }
  const Eigen::VectorXd pa = a.residual_correlation({2}), pb = b.residual_correlation({2});
  EXPECT_NEAR((pa - pb).cwiseAbs().maxCoeff(), 0.0, 1e-5);
  // Whitened groups have the identity as their own covariance (up to the ridge).
  for (const auto& g : w.groups()) {
    const Eigen::MatrixXd c = w.covariance().block(g.offset, g.offset, g.dims, g.dims);
    EXPECT_LT((c - Eigen::MatrixXd::Identity(g.dims, g.dims)).cwiseAbs().maxCoeff(), 2e-3);
  }
}

TEST(FeatureSelection, LongestPrefixWithinBudget) {
  const std::vector<double> cum{2.0, 5.5, 9.0};
  EXPECT_EQ(longest_prefix_within(cum, 1.9), 0);
  EXPECT_EQ(longest_prefix_within(cum, 2.0), 1);
  EXPECT_EQ(longest_prefix_within(cum, 9.0 - 1e-13), 3);  // sums in another order
  EXPECT_EQ(longest_prefix_within(cum, 8.9), 2);
  EXPECT_EQ(longest_prefix_within(cum, 100.0), 3);
}

TEST(FeatureSelection, BadInputIsAnInputError) {
  EXPECT_THROW(parse_selection_method("lasso"), core::InputError);
  EXPECT_EQ(parse_selection_method("omp"), SelectionMethod::kOrthogonalMatchingPursuit);
  EXPECT_EQ(parse_selection_method("fr"), SelectionMethod::kForwardRegression);
  const Data d = redundant_problem(200, 1);
  EXPECT_THROW(group_moments(d.x, d.y, slices({{"a", 2}, {"b", 3}})), core::InputError);
  EXPECT_THROW(group_moments(d.x, d.y.head(100), d.groups), core::InputError);
  const Eigen::VectorXf constant = Eigen::VectorXf::Constant(200, 2.0f);
  EXPECT_THROW(group_moments(d.x, constant, d.groups), core::InputError);
  const WhitenedGroups w(group_moments(d.x, d.y, d.groups));
  EXPECT_THROW(greedy_sequence(w, {1.0, 2.0}, SelectionMethod::kForwardRegression),
               core::InputError);
  EXPECT_THROW(greedy_sequence(w, {1.0, 0.0, 2.0}, SelectionMethod::kForwardRegression),
               core::InputError);
  EXPECT_THROW(all_subsets(w, {1.0, -1.0, 2.0}), core::InputError);
}

}  // namespace
}  // namespace thicket::perception
