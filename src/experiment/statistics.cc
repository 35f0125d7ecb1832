#include "thicket/experiment/statistics.h"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace thicket::experiment {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = 1e-15;
constexpr int kMaxIterations = 500;

void check_confidence(double confidence) {
  if (!(confidence > 0 && confidence < 1)) {
    throw std::invalid_argument("confidence must be in (0, 1)");
  }
}

void check_probability(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("probability must be in (0, 1)");
}

// Continued fraction of the incomplete beta function (modified Lentz).
double beta_fraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) break;
  }
  return h;
}

// The root of the increasing function cdf(x) = p on [lo, inf), by bisection from a doubled
// bracket; cdf must reach p.
template <typename Cdf>
double invert_increasing(const Cdf& cdf, double p, double lo, double hi) {
  while (cdf(hi) < p) {
    lo = hi;
    hi *= 2;
  }
  for (int i = 0; i < kMaxIterations && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double normal_quantile(double p) {
  check_probability(p);
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow || p > 1 - kLow) {
    const double q = std::sqrt(-2 * std::log(p < kLow ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - kLow) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  // One Halley step on the exact CDF brings the relative error to about 1e-15.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double regularized_gamma_p(double a, double x) {
  if (!(a > 0) || x < 0) throw std::invalid_argument("regularized_gamma_p needs a > 0, x >= 0");
  if (x == 0) return 0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1) {  // series
    double ap = a, del = 1 / a, sum = del;
    for (int n = 0; n < kMaxIterations; ++n) {
      ap += 1;
      del *= x / ap;
      sum += del;
      if (std::abs(del) < std::abs(sum) * kEps) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  constexpr double kTiny = 1e-300;
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i <= kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) break;
  }
  return 1 - std::exp(log_prefix) * h;
}

double regularized_beta(double x, double a, double b) {
  if (!(a > 0 && b > 0) || x < 0 || x > 1) {
    throw std::invalid_argument("regularized_beta needs a, b > 0 and x in [0, 1]");
  }
  if (x == 0 || x == 1) return x;
  const double log_bt =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1) / (a + b + 2)) return std::exp(log_bt) * beta_fraction(x, a, b) / a;
  return 1 - std::exp(log_bt) * beta_fraction(1 - x, b, a) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("student_t_cdf needs dof > 0");
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double tail = 0.5 * regularized_beta(dof / (dof + t * t), dof / 2, 0.5);
  return t >= 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  check_probability(p);
  if (!(dof > 0)) throw std::invalid_argument("student_t_quantile needs dof > 0");
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  // Bisection on the upper tail, which keeps precision for p near 1.
  const auto upper_tail = [&](double t) {
    return -0.5 * regularized_beta(dof / (dof + t * t), dof / 2, 0.5);
  };
  return invert_increasing(upper_tail, -(1 - p), 0.0, 1.0);
}

double chi_square_cdf(double x, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("chi_square_cdf needs dof > 0");
  if (x <= 0) return 0;
  if (std::isinf(x)) return 1;
  return regularized_gamma_p(dof / 2, x / 2);
}

double chi_square_quantile(double p, double dof) {
  check_probability(p);
  if (!(dof > 0)) throw std::invalid_argument("chi_square_quantile needs dof > 0");
  // Wilson-Hilferty start, then Newton on the CDF kept inside a bisection bracket.
  const double z = normal_quantile(p), h = 2 / (9 * dof);
  double x = dof * std::pow(std::max(1 - h + z * std::sqrt(h), 0.05), 3);
  double lo = 0, hi = kInf;
  const double half = dof / 2;
  const double log_norm = half * std::log(2.0) + std::lgamma(half);
  for (int i = 0; i < kMaxIterations; ++i) {
    const double f = chi_square_cdf(x, dof) - p;
    if (f == 0) return x;
    (f < 0 ? lo : hi) = x;
    const double pdf = std::exp((half - 1) * std::log(x) - x / 2 - log_norm);
    double next = pdf > 0 ? x - f / pdf : kNaN;
    if (!(next > lo && next < hi)) next = std::isinf(hi) ? 2 * x : 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-15 * x) return next;
    x = next;
  }
  return x;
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

}  // namespace thicket::experiment
