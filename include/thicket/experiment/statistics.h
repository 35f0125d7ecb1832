// Confidence intervals for the measures of Dey, Shankar, Zeng et al. (sec. "Experiments":
// trees avoided, and the distance flown between interventions), pooled over the seeded runs
// of one condition of `thicket experiment`.
// - Means of per-run values: Student's t interval (t quantiles from Boost.Math).
// - Proportions (trees avoided, large, small, overall; counts pooled over runs): the Wilson
//   score interval (Wilson 1927; Brown, Cai, DasGupta 2001).
// - Events over a distance (interventions): the exact Poisson interval of Garwood (1936) on
//   the count, from chi-square quantiles (Boost.Math).
#pragma once

#include <vector>

namespace thicket::experiment {

// An estimate and its two-sided interval; a bound with no information is +-infinity and an
// estimate from no data is NaN.
struct Interval {
  double estimate = 0;
  double lower = 0;
  double upper = 0;
};

// Standard normal quantile.
double normal_quantile(double p);
// CDF and quantile of Student's t with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);
double student_t_quantile(double p, double dof);
// CDF and quantile of the chi-square distribution with `dof` > 0 degrees of freedom.
double chi_square_cdf(double x, double dof);
double chi_square_quantile(double p, double dof);

// Mean of `values` with the t interval at `confidence`; one value gives (-inf, inf), none NaN.
Interval mean_interval(const std::vector<double>& values, double confidence = 0.95);
// successes / trials with the Wilson score interval; no trials gives NaN in [0, 1].
Interval wilson_interval(long successes, long trials, double confidence = 0.95);
// The Garwood interval of a Poisson mean from `events` observed: [chi2(a/2, 2k) / 2,
// chi2(1 - a/2, 2k + 2) / 2], the lower bound 0 for no events.
Interval poisson_interval(long events, double confidence = 0.95);
// Mean distance between events over `distance`: distance / (events + 1) (the flight's
// measure), with the interval distance / Garwood's bounds on the count (upper +inf for 0).
Interval distance_between_events(double distance, long events, double confidence = 0.95);

// Two event rates compared (interventions of two conditions over the distances they flew on
// the same seeds): the exact conditional test. Under equal rates, given n = events_a +
// events_b, events_a is Binomial(n, distance_a / (distance_a + distance_b)) (Przyborowski and
// Wilenski 1940; Lehmann and Romano, Testing Statistical Hypotheses, sec. 4.5). The two-sided
// p-value sums the probabilities of the outcomes no likelier than the one observed (as R's
// binom.test); 1 when there are no events.
double conditional_binomial_p(long events_a, double distance_a, long events_b, double distance_b);

}  // namespace thicket::experiment
