#include "thicket/perception/feature_selection.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "thicket/core/errors.h"

namespace thicket::perception {

SelectionMethod parse_selection_method(const std::string& text) {
  if (text == "fr") return SelectionMethod::kForwardRegression;
  if (text == "omp") return SelectionMethod::kOrthogonalMatchingPursuit;
  throw core::InputError("selection method '" + text + "': expected omp or fr");
}

std::string to_string(SelectionMethod method) {
  return method == SelectionMethod::kForwardRegression ? "fr" : "omp";
}

GroupMoments group_moments(FeatureRows x, TargetVector y, const std::vector<GroupSlice>& groups) {
  if (x.rows() == 0) throw core::InputError("feature selection: no rows");
  if (y.size() != x.rows()) {
    throw core::InputError("feature selection: " + std::to_string(x.rows()) + " rows but " +
                           std::to_string(y.size()) + " targets");
  }
  int offset = 0;
  for (const auto& g : groups) {
    if (g.offset != offset || g.dims <= 0) {
      throw core::InputError("feature selection: group " + g.name +
                             " does not follow the previous one in the columns");
    }
    offset += g.dims;
  }
  if (groups.empty() || offset != x.cols()) {
    throw core::InputError("feature selection: the groups cover " + std::to_string(offset) +
                           " columns, the rows have " + std::to_string(x.cols()));
  }
  if (!y.allFinite()) throw core::InputError("feature selection: a target is not finite");
  const Standardizer st = Standardizer::fit(x);  // checks x is finite
  const Eigen::Index n = x.rows(), d = x.cols();
  double y_mean = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) y_mean += y[i];
  y_mean /= static_cast<double>(n);
  double y_var = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) y_var += (y[i] - y_mean) * (y[i] - y_mean);
  y_var /= static_cast<double>(n);
  if (!(y_var > 0.0)) throw core::InputError("feature selection: the target is constant");

  GroupMoments m;
  m.groups = groups;
  m.rows = n;
  m.target_variance = y_var;
  m.covariance = Eigen::MatrixXd::Zero(d, d);
  m.cross = Eigen::VectorXd::Zero(d);
  const Eigen::RowVectorXd mean = st.mean().transpose();
  const Eigen::RowVectorXd inv_scale = st.scale().cwiseInverse().transpose();
  constexpr Eigen::Index kBlock = 2048;
  Eigen::MatrixXd z;
  Eigen::VectorXd yc;
  for (Eigen::Index r0 = 0; r0 < n; r0 += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - r0);
    z = x.middleRows(r0, rows).cast<double>();
    z.rowwise() -= mean;
    z.array().rowwise() *= inv_scale.array();
    yc = y.segment(r0, rows).cast<double>().array() - y_mean;
    m.covariance.selfadjointView<Eigen::Lower>().rankUpdate(z.transpose());
    m.cross.noalias() += z.transpose() * yc;
  }
  m.covariance = m.covariance.selfadjointView<Eigen::Lower>();
  m.covariance /= static_cast<double>(n);
  m.cross /= static_cast<double>(n);
  return m;
}

WhitenedGroups::WhitenedGroups(const GroupMoments& m, const SelectionOptions& opts)
    : slices_(m.groups), var_y_(m.target_variance), ridge_(opts.ridge) {
  if (!(opts.ridge > 0.0)) throw core::InputError("feature selection: ridge must be > 0");
  const Eigen::Index d = m.covariance.rows();
  if (m.covariance.cols() != d || m.cross.size() != d || slices_.empty() ||
      slices_.back().offset + slices_.back().dims != d) {
    throw core::InputError("feature selection: moments of inconsistent sizes");
  }
  // Block-diagonal W with W_g = (G_gg + ridge I)^(-1/2).
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(d, d);
  for (const auto& g : slices_) {
    Eigen::MatrixXd c = m.covariance.block(g.offset, g.offset, g.dims, g.dims);
    c.diagonal().array() += opts.ridge;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
    w.block(g.offset, g.offset, g.dims, g.dims) =
        eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
        eig.eigenvectors().transpose();
  }
  cov_ = w * m.covariance * w;  // W is symmetric
  cross_ = w * m.cross;
}

std::vector<int> WhitenedGroups::columns_of(const std::vector<int>& subset) const {
  std::vector<int> cols;
  for (const int g : subset) {
    if (g < 0 || g >= group_count()) {
      throw core::InputError("feature selection: group index " + std::to_string(g) +
                             " out of range");
    }
    const auto& s = slices_[static_cast<std::size_t>(g)];
    for (int j = 0; j < s.dims; ++j) cols.push_back(s.offset + j);
  }
  return cols;
}

Eigen::VectorXd WhitenedGroups::fit(const std::vector<int>& cols) const {
  const auto k = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd a(k, k);
  Eigen::VectorXd b(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    b[i] = cross_[cols[static_cast<std::size_t>(i)]];
    for (Eigen::Index j = 0; j < k; ++j) {
      a(i, j) = cov_(cols[static_cast<std::size_t>(i)], cols[static_cast<std::size_t>(j)]);
    }
  }
  a.diagonal().array() += ridge_;
  return a.ldlt().solve(b);
}

double WhitenedGroups::explained_variance(const std::vector<int>& subset) const {
  if (subset.empty()) return 0.0;
  const auto cols = columns_of(subset);
  const Eigen::VectorXd w = fit(cols);
  double f = 0.0;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    f += cross_[cols[i]] * w[static_cast<Eigen::Index>(i)];
  }
  return f / var_y_;
}

double WhitenedGroups::explained_variance_of_mask(std::uint32_t mask) const {
  std::vector<int> subset;
  for (int g = 0; g < group_count(); ++g) {
    if (mask & (1u << g)) subset.push_back(g);
  }
  return explained_variance(subset);
}

Eigen::VectorXd WhitenedGroups::residual_correlation(const std::vector<int>& subset) const {
  Eigen::VectorXd r = cross_;  // covariance of every whitened feature with the residual
  if (!subset.empty()) {
    const auto cols = columns_of(subset);
    const Eigen::VectorXd w = fit(cols);
    for (std::size_t i = 0; i < cols.size(); ++i) {
      r -= cov_.col(cols[i]) * w[static_cast<Eigen::Index>(i)];
    }
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(group_count());
  for (int g = 0; g < group_count(); ++g) {
    if (std::find(subset.begin(), subset.end(), g) != subset.end()) continue;
    const auto& s = slices_[static_cast<std::size_t>(g)];
    out[g] = r.segment(s.offset, s.dims).squaredNorm() / var_y_;
  }
  return out;
}

namespace {

void check_costs(const WhitenedGroups& groups, const std::vector<double>& costs_ms) {
  if (static_cast<int>(costs_ms.size()) != groups.group_count()) {
    throw core::InputError("feature selection: " + std::to_string(costs_ms.size()) + " costs for " +
                           std::to_string(groups.group_count()) + " groups");
  }
  for (std::size_t i = 0; i < costs_ms.size(); ++i) {
    if (!(costs_ms[i] > 0.0) || !std::isfinite(costs_ms[i])) {
      throw core::InputError("feature selection: the cost of group " + groups.groups()[i].name +
                             " must be a positive number of milliseconds");
    }
  }
}

}  // namespace

std::vector<SelectionStep> greedy_sequence(const WhitenedGroups& groups,
                                           const std::vector<double>& costs_ms,
                                           SelectionMethod method) {
  check_costs(groups, costs_ms);
  std::vector<int> chosen;
  std::vector<SelectionStep> steps;
  double f = 0.0, cumulative = 0.0;
  while (static_cast<int>(chosen.size()) < groups.group_count()) {
    Eigen::VectorXd gain = Eigen::VectorXd::Zero(groups.group_count());
    if (method == SelectionMethod::kOrthogonalMatchingPursuit) {
      gain = groups.residual_correlation(chosen);
    } else {
      for (int g = 0; g < groups.group_count(); ++g) {
        if (std::find(chosen.begin(), chosen.end(), g) != chosen.end()) continue;
        auto with = chosen;
        with.push_back(g);
        gain[g] = groups.explained_variance(with) - f;
      }
    }
    int best = -1;
    double best_score = 0.0;
    for (int g = 0; g < groups.group_count(); ++g) {
      if (std::find(chosen.begin(), chosen.end(), g) != chosen.end()) continue;
      const double score = gain[g] / costs_ms[static_cast<std::size_t>(g)];
      if (best < 0 || score > best_score) {
        best = g;
        best_score = score;
      }
    }
    chosen.push_back(best);
    f = groups.explained_variance(chosen);
    cumulative += costs_ms[static_cast<std::size_t>(best)];
    SelectionStep s;
    s.group = best;
    s.name = groups.groups()[static_cast<std::size_t>(best)].name;
    s.cost_ms = costs_ms[static_cast<std::size_t>(best)];
    s.cumulative_ms = cumulative;
    s.criterion = gain[best];
    s.explained_variance = f;
    steps.push_back(s);
  }
  return steps;
}

std::vector<SubsetScore> all_subsets(const WhitenedGroups& groups,
                                     const std::vector<double>& costs_ms) {
  check_costs(groups, costs_ms);
  const int k = groups.group_count();
  if (k > 20) throw core::InputError("feature selection: too many groups to enumerate (> 20)");
  std::vector<SubsetScore> out;
  for (std::uint32_t mask = 1; mask < (1u << k); ++mask) {
    SubsetScore s;
    s.mask = mask;
    for (int g = 0; g < k; ++g) {
      if (mask & (1u << g)) s.cost_ms += costs_ms[static_cast<std::size_t>(g)];
    }
    s.explained_variance = groups.explained_variance_of_mask(mask);
    out.push_back(s);
  }
  return out;
}

namespace {

// Budgets compare sums of the same costs added in different orders.
bool within(double cost_ms, double budget_ms) { return cost_ms <= budget_ms * (1 + 1e-9) + 1e-12; }

}  // namespace

int longest_prefix_within(const std::vector<double>& cumulative_ms, double budget_ms) {
  int n = 0;
  while (n < static_cast<int>(cumulative_ms.size()) &&
         within(cumulative_ms[static_cast<std::size_t>(n)], budget_ms)) {
    ++n;
  }
  return n;
}

std::vector<BudgetComparison> compare_with_best(const std::vector<SelectionStep>& sequence,
                                                const std::vector<SubsetScore>& subsets) {
  std::vector<double> budgets;
  for (const auto& s : subsets) budgets.push_back(s.cost_ms);
  std::sort(budgets.begin(), budgets.end());
  budgets.erase(
      std::unique(budgets.begin(), budgets.end(), [](double a, double b) { return within(b, a); }),
      budgets.end());
  std::vector<double> cumulative;
  for (const auto& s : sequence) cumulative.push_back(s.cumulative_ms);
  std::vector<BudgetComparison> out;
  for (const double budget : budgets) {
    BudgetComparison c;
    c.budget_ms = budget;
    c.greedy_prefix = longest_prefix_within(cumulative, budget);
    c.greedy_explained_variance =
        c.greedy_prefix > 0
            ? sequence[static_cast<std::size_t>(c.greedy_prefix - 1)].explained_variance
            : 0.0;
    for (const auto& s : subsets) {
      if (within(s.cost_ms, budget) &&
          (c.best_mask == 0 || s.explained_variance > c.best_explained_variance)) {
        c.best_mask = s.mask;
        c.best_cost_ms = s.cost_ms;
        c.best_explained_variance = s.explained_variance;
      }
    }
    c.ratio = c.best_explained_variance > 0.0
                  ? c.greedy_explained_variance / c.best_explained_variance
                  : 1.0;
    out.push_back(c);
  }
  return out;
}

}  // namespace thicket::perception
