#include "thicket/world/ground.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/config.h"
#include "thicket/core/random.h"

namespace thicket::world {

void describe(core::ConfigSchema& s, const std::string& p, GroundOptions& o) {
  s.add(p + ".undulation_m", &o.undulation_m, "m", "amplitude of the ground's undulation (0: flat)")
      .min(0)
      .max(5);
  s.add(p + ".wavelength_m", &o.wavelength_m, "m", "wavelength of the undulation").min(5);
  s.check(p + ".undulation_m", "must be at most wavelength_m / 20 (gentle slopes)",
          [&o] { return o.undulation_m <= o.wavelength_m / 20; });
}

Ground::Ground(const GroundOptions& opts, std::uint64_t seed) : opts_(opts), seed_(seed) {
  core::validate(opts_, "world.ground");
  k_ = 2 * core::kPi / opts_.wavelength_m;
  phase_x_ = 2 * core::kPi * core::hash_to_unit(core::hash_cell(seed, 1, 0));
  phase_y_ = 2 * core::kPi * core::hash_to_unit(core::hash_cell(seed, 2, 0));
  phase_d_ = 2 * core::kPi * core::hash_to_unit(core::hash_cell(seed, 3, 0));
  // |grad h| <= A k |(2/3 + 0.2, 0.8 * 2/3 + 0.2)| from the derivatives in evaluate().
  max_slope_ = opts_.undulation_m * k_ * std::hypot(2.0 / 3.0 + 0.2, 0.8 * 2.0 / 3.0 + 0.2);
}

namespace {

// sin and cos by a table of kSteps per turn, linearly interpolated: within 8e-8 of the
// library's, a tenth of its time. For the ray's crossing only: height() stays exact.
class SinCosTable {
 public:
  static constexpr int kSteps = 8192;
  SinCosTable() {
    for (int i = 0; i <= kSteps; ++i) {
      sin_[i] = std::sin(2 * core::kPi * i / kSteps);
      cos_[i] = std::cos(2 * core::kPi * i / kSteps);
    }
  }
  void operator()(double angle, double& s, double& c) const {
    const double x = angle * (kSteps / (2 * core::kPi));
    const double fl = std::floor(x);
    const double frac = x - fl;
    const long i = static_cast<long>(fl) & (kSteps - 1);
    s = sin_[i] + frac * (sin_[i + 1] - sin_[i]);
    c = cos_[i] + frac * (cos_[i + 1] - cos_[i]);
  }

 private:
  double sin_[kSteps + 1], cos_[kSteps + 1];
};

const SinCosTable& sincos_table() {
  static const SinCosTable table;
  return table;
}

struct ExactSinCos {
  void operator()(double angle, double& s, double& c) const { ::sincos(angle, &s, &c); }
};

}  // namespace

// h = A * (2/3 sin(kx + a) cos(0.8 ky + b) + 1/3 sin(0.6 k (x + y) + c)), |h| <= A, and its
// gradient, with sin and cos from `sincos`.
template <typename SinCos>
void Ground::evaluate(double x, double y, const SinCos& sincos, double& h, double& dhdx,
                      double& dhdy) const {
  const double a = opts_.undulation_m;
  double sx, cx, sy, cy, sd, cd;
  sincos(k_ * x + phase_x_, sx, cx);
  sincos(0.8 * k_ * y + phase_y_, sy, cy);
  sincos(0.6 * k_ * (x + y) + phase_d_, sd, cd);
  h = a * ((2.0 / 3.0) * sx * cy + (1.0 / 3.0) * sd);
  dhdx = a * ((2.0 / 3.0) * k_ * cx * cy + (1.0 / 3.0) * 0.6 * k_ * cd);
  dhdy = a * (-(2.0 / 3.0) * 0.8 * k_ * sx * sy + (1.0 / 3.0) * 0.6 * k_ * cd);
}

double Ground::height(double x, double y) const {
  if (flat()) return 0.0;
  double h, hx, hy;
  evaluate(x, y, ExactSinCos{}, h, hx, hy);
  return h;
}

Vec3 Ground::normal(double x, double y) const {
  if (flat()) return Vec3::UnitZ();
  double h, hx, hy;
  evaluate(x, y, ExactSinCos{}, h, hx, hy);
  return Vec3(-hx, -hy, 1).normalized();
}

void Ground::surface(double x, double y, double& h, double& dhdx, double& dhdy) const {
  evaluate(x, y, sincos_table(), h, dhdx, dhdy);
}

std::optional<SurfaceHit> Ground::intersect(const Ray& ray, double t_max) const {
  const Vec3& o = ray.origin;
  const Vec3& d = ray.direction;
  if (flat()) {
    if (d.z() >= 0 || o.z() <= 0) return std::nullopt;
    const double t = -o.z() / d.z();
    if (t >= t_max) return std::nullopt;
    return SurfaceHit{t, Vec3::UnitZ()};
  }
  // f(t): height of the ray above the surface at t.
  const double a = opts_.undulation_m;
  auto f = [&](double t) {
    const Vec3 p = o + t * d;
    double h, hx, hy;
    surface(p.x(), p.y(), h, hx, hy);
    return p.z() - h;
  };
  const double f0 = f(0);
  if (f0 <= 0) return std::nullopt;  // starts below the ground
  // Only the band |z| <= A can hold the surface.
  double t0 = 0, t1 = t_max;
  if (std::abs(d.z()) > 1e-12) {
    const double ta = (a - o.z()) / d.z(), tb = (-a - o.z()) / d.z();
    t0 = std::max(0.0, std::min(ta, tb));
    t1 = std::min(t_max, std::max(ta, tb));
  } else if (std::abs(o.z()) > a) {
    return std::nullopt;
  }
  t1 = std::min(t1, kMaxMarchM);
  if (t0 >= t1) return std::nullopt;
  // The crossing in [lo, hi] (f(lo) > 0 >= f(hi), one crossing there) by Newton's steps, kept
  // inside the bracket (bisection when a step leaves it).
  const auto refine = [&](double lo, double hi, double t) {
    double h = 0, hx = 0, hy = 0;
    for (int i = 0; i < 60; ++i) {
      const Vec3 p = o + t * d;
      surface(p.x(), p.y(), h, hx, hy);
      const double ft = p.z() - h;
      (ft > 0 ? lo : hi) = t;
      const double df = d.z() - hx * d.x() - hy * d.y();
      const double next = df < 0 ? t - ft / df : 0.5 * (lo + hi);
      if (ft == 0 || std::abs(next - t) <= 1e-10 * std::max(1.0, t)) {
        t = std::clamp(next, lo, hi);
        break;
      }
      t = next > lo && next < hi ? next : 0.5 * (lo + hi);
      if (hi - lo <= 1e-10 * std::max(1.0, hi)) break;
    }
    return SurfaceHit{t, Vec3(-hx, -hy, 1).normalized()};  // the last step's, within 1e-9 m
  };
  const double d_xy = std::hypot(d.x(), d.y());
  if (-d.z() > max_slope_ * d_xy) {
    // Descending faster than any slope: f falls strictly, one crossing at most in [t0, t1];
    // Newton from the plane through the ground under the origin.
    const bool band_floor = std::abs(o.z() + t1 * d.z() + a) < 1e-9 * std::max(1.0, t1);
    if (!band_floor && f(t1) > 0) return std::nullopt;  // beyond t_max (at z = -A, f <= 0)
    const double guess = f0 / -d.z();  // the plane through the ground under the origin
    return refine(t0, t1, std::clamp(guess, t0, t1));
  }
  // Otherwise march with a curvature bound: along the ray |f''| <= C, so f(t + s) >= f + f' s
  // - C s^2 / 2, and no crossing comes before the first root of that bound (steps as long
  // as Newton's near a crossing, far longer than a Lipschitz bound's when the ray skims).
  const double curvature = kCurvatureBound * a * k_ * k_ * d_xy * d_xy;
  double t = t0;
  for (int i = 0; i < kMaxSteps; ++i) {
    const Vec3 p = o + t * d;
    double h, hx, hy;
    surface(p.x(), p.y(), h, hx, hy);
    const double ft = p.z() - h;
    if (ft <= 1e-9 * std::max(1.0, t)) return SurfaceHit{t, Vec3(-hx, -hy, 1).normalized()};
    const double fp = d.z() - hx * d.x() - hy * d.y();
    const double step = (fp + std::sqrt(fp * fp + 2 * curvature * ft)) / curvature;
    t += std::max(step, 1e-12 * std::max(1.0, t));
    if (t >= t1) return std::nullopt;
  }
  return std::nullopt;  // gave up: a ray skimming the surface for kilometres
}

}  // namespace thicket::world
