#include "thicket/experiment/statistics.h"

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace thicket::experiment {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_confidence(double confidence) {
  if (!(confidence > 0 && confidence < 1)) {
    throw std::invalid_argument("confidence must be in (0, 1)");
  }
}

void check_probability(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("probability must be in (0, 1)");
}

}  // namespace

double normal_quantile(double p) {
  check_probability(p);
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("student_t_cdf needs dof > 0");
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  return boost::math::cdf(boost::math::students_t_distribution<double>(dof), t);
}

double student_t_quantile(double p, double dof) {
  check_probability(p);
  if (!(dof > 0)) throw std::invalid_argument("student_t_quantile needs dof > 0");
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

double chi_square_cdf(double x, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("chi_square_cdf needs dof > 0");
  if (x <= 0) return 0;
  if (std::isinf(x)) return 1;
  return boost::math::cdf(boost::math::chi_squared_distribution<double>(dof), x);
}

double chi_square_quantile(double p, double dof) {
  check_probability(p);
  if (!(dof > 0)) throw std::invalid_argument("chi_square_quantile needs dof > 0");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

Interval mean_interval(const std::vector<double>& values, double confidence) {
  check_confidence(confidence);
  const std::size_t n = values.size();
  if (n == 0) return {kNaN, kNaN, kNaN};
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (n == 1) return {mean, -kInf, kInf};
  double ss = 0;
  for (double v : values) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / (n - 1));
  const double half = student_t_quantile(1 - (1 - confidence) / 2, static_cast<double>(n - 1)) *
                      sd / std::sqrt(static_cast<double>(n));
  return {mean, mean - half, mean + half};
}

Interval wilson_interval(long successes, long trials, double confidence) {
  check_confidence(confidence);
  if (successes < 0 || successes > trials) {
    throw std::invalid_argument("wilson_interval needs 0 <= successes <= trials");
  }
  if (trials == 0) return {kNaN, 0, 1};
  const double n = static_cast<double>(trials), p = successes / n;
  const double z = normal_quantile(1 - (1 - confidence) / 2), z2 = z * z;
  const double denom = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / denom;
  return {p, successes == 0 ? 0.0 : std::max(0.0, centre - half),
          successes == trials ? 1.0 : std::min(1.0, centre + half)};
}

Interval poisson_interval(long events, double confidence) {
  check_confidence(confidence);
  if (events < 0) throw std::invalid_argument("poisson_interval needs events >= 0");
  const double alpha = 1 - confidence, k = static_cast<double>(events);
  const double lower = events == 0 ? 0.0 : chi_square_quantile(alpha / 2, 2 * k) / 2;
  const double upper = chi_square_quantile(1 - alpha / 2, 2 * k + 2) / 2;
  return {k, lower, upper};
}

Interval distance_between_events(double distance, long events, double confidence) {
  if (distance < 0) throw std::invalid_argument("distance_between_events needs distance >= 0");
  const Interval count = poisson_interval(events, confidence);
  return {distance / static_cast<double>(events + 1), distance / count.upper,
          count.lower > 0 ? distance / count.lower : kInf};
}

double conditional_binomial_p(long events_a, double distance_a, long events_b, double distance_b) {
  if (events_a < 0 || events_b < 0 || !(distance_a > 0) || !(distance_b > 0)) {
    throw std::invalid_argument("conditional_binomial_p needs events >= 0 and distances > 0");
  }
  const long n = events_a + events_b;
  if (n == 0) return 1.0;
  const boost::math::binomial_distribution<double> bin(static_cast<double>(n),
                                                       distance_a / (distance_a + distance_b));
  const double observed = boost::math::pdf(bin, static_cast<double>(events_a));
  double p = 0;
  for (long k = 0; k <= n; ++k) {
    const double pk = boost::math::pdf(bin, static_cast<double>(k));
    if (pk <= observed * (1 + 1e-7)) p += pk;
  }
  return std::min(1.0, p);
}

}  // namespace thicket::experiment
