// Budgeted feature-group selection (Dey, Shankar, Zeng et al., sec. "Budgeted Feature
// Selection"), after Hu, Grubb, Bagnell, Hebert 2014, "Efficient feature group sequencing for
// anytime linear prediction" (arXiv:1409.5495): every group g costs c_g milliseconds; whiten
// each group by its own covariance, then build an anytime sequence greedily, adding at each
// step the group with the largest gain in explained variance per millisecond.
//
// Model. Features are standardised per column; the target is centred. With G = the
// covariance of the standardised features and b their covariance with the target, a group's
// whitening is W_g = (G_gg + ridge I)^(-1/2), so that the whitened group has (nearly) the
// identity as covariance. The explained variance of a subset S of groups is the ridge one,
//   F(S) = b_S^T (G_SS + ridge I)^(-1) b_S   (whitened features),
// reported as a share of the target's variance (an R^2 in [0, 1], never falling when a group
// is added). Two greedy rules choose the next group g not in S:
//   FR  (forward regression): refit with each candidate, gain = F(S + g) - F(S);
//   OMP (orthogonal matching pursuit): gain proxy |r_g|^2 = r_g^T C_g^-1 r_g, with r_g the
//       covariance of the group's (whitened) features with the residual of the fit on S;
//       only the chosen group is refitted.
// Both divide the gain by c_g. Every group ends up in the sequence (redundant ones last), so
// that a model exists for every prefix; for a budget B the longest prefix within B is used.
//
// The exact check: with few groups (the paper's six give 63 subsets) every subset is scored,
// and the best subset within each budget is compared with the greedy prefix within it.
//
// Pure numerics: the caller computes the moments once from feature rows (group_moments) and
// everything else works on the d x d moments.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "thicket/perception/feature_set.h"
#include "thicket/perception/standardizer.h"

namespace thicket::perception {

enum class SelectionMethod { kForwardRegression, kOrthogonalMatchingPursuit };

// "fr" or "omp" (core::InputError otherwise).
SelectionMethod parse_selection_method(const std::string& text);
std::string to_string(SelectionMethod method);  // "fr" or "omp"

struct SelectionOptions {
  // Ridge added to each group's covariance before whitening and to the normal equations of
  // every fit, in units of the variance of a standardised feature (1).
  double ridge = 1e-3;
};

// The second moments of standardised features and a centred target: all the selection needs.
struct GroupMoments {
  std::vector<GroupSlice> groups;  // column ranges of the groups (side by side, in order)
  Eigen::MatrixXd covariance;      // d x d, of the standardised features
  Eigen::VectorXd cross;           // d, covariance of the standardised features with y
  double target_variance = 0.0;    // of y
  std::int64_t rows = 0;
};

// One pass over the rows (accumulated in double over blocks of rows). `groups` must tile the
// columns of x in order. Throws core::InputError for no rows, a layout that does not tile x,
// a target of another length, a non-finite value or a constant target.
GroupMoments group_moments(FeatureRows x, TargetVector y, const std::vector<GroupSlice>& groups);

// The moments after each group is whitened by its own (ridge-regularised) covariance.
class WhitenedGroups {
 public:
  WhitenedGroups(const GroupMoments& moments, const SelectionOptions& opts = {});

  int group_count() const { return static_cast<int>(slices_.size()); }
  const std::vector<GroupSlice>& groups() const { return slices_; }
  const Eigen::MatrixXd& covariance() const { return cov_; }  // whitened, d x d
  const Eigen::VectorXd& cross() const { return cross_; }     // whitened, d

  // F(S) / var(y) of the groups `subset` (indices into groups(); empty: 0).
  double explained_variance(const std::vector<int>& subset) const;
  // The same for a bit mask (bit i: group i).
  double explained_variance_of_mask(std::uint32_t mask) const;
  // The OMP proxy |r_g|^2 / var(y) of every group for the fit on `subset` (0 for members).
  Eigen::VectorXd residual_correlation(const std::vector<int>& subset) const;

 private:
  Eigen::VectorXd fit(const std::vector<int>& columns) const;  // weights on those columns
  std::vector<int> columns_of(const std::vector<int>& subset) const;

  std::vector<GroupSlice> slices_;
  Eigen::MatrixXd cov_;
  Eigen::VectorXd cross_;
  double var_y_ = 1.0;
  double ridge_ = 1e-3;
};

// One step of a greedy sequence.
struct SelectionStep {
  int group = 0;                    // index into the groups
  std::string name;                 // its name
  double cost_ms = 0.0;             // its cost
  double cumulative_ms = 0.0;       // cost of the prefix ending here
  double criterion = 0.0;           // the gain the rule saw (FR exact, OMP proxy), share of var(y)
  double explained_variance = 0.0;  // F(prefix) / var(y), after the refit
};

// The anytime sequence of every group. costs_ms: one per group, each > 0 (core::InputError
// otherwise). Ties go to the lower group index.
std::vector<SelectionStep> greedy_sequence(const WhitenedGroups& groups,
                                           const std::vector<double>& costs_ms,
                                           SelectionMethod method);

// Every non-empty subset (mask = bit i for group i), in mask order; at most 20 groups.
struct SubsetScore {
  std::uint32_t mask = 0;
  double cost_ms = 0.0;
  double explained_variance = 0.0;
};
std::vector<SubsetScore> all_subsets(const WhitenedGroups& groups,
                                     const std::vector<double>& costs_ms);

// The best subset within a budget against the greedy prefix within it.
struct BudgetComparison {
  double budget_ms = 0.0;
  int greedy_prefix = 0;  // groups of the longest greedy prefix within the budget
  double greedy_explained_variance = 0.0;
  std::uint32_t best_mask = 0;  // the best subset with cost <= budget
  double best_cost_ms = 0.0;
  double best_explained_variance = 0.0;
  double ratio = 1.0;  // greedy / best (1 when both explain nothing)
};

// One comparison per distinct subset cost at least the cheapest group's (the budgets at which
// the best subset can change; between two of them neither side changes), in increasing
// order of budget.
std::vector<BudgetComparison> compare_with_best(const std::vector<SelectionStep>& sequence,
                                                const std::vector<SubsetScore>& subsets);

// The number of leading steps whose cumulative cost is within budget_ms (0: not even the
// first). cumulative_ms must not decrease.
int longest_prefix_within(const std::vector<double>& cumulative_ms, double budget_ms);

}  // namespace thicket::perception
