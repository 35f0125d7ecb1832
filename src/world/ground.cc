#include "thicket/world/ground.h"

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
  // |grad h| <= A k |(2/3 + 0.2, 0.8 * 2/3 + 0.2)| from the derivatives in normal().
  max_slope_ = opts_.undulation_m * k_ * std::hypot(2.0 / 3.0 + 0.2, 0.8 * 2.0 / 3.0 + 0.2);
}

// h = A * (2/3 sin(kx + a) cos(0.8 ky + b) + 1/3 sin(0.6 k (x + y) + c)), |h| <= A.
double Ground::height(double x, double y) const {
  if (flat()) return 0.0;
  return opts_.undulation_m *
         ((2.0 / 3.0) * std::sin(k_ * x + phase_x_) * std::cos(0.8 * k_ * y + phase_y_) +
          (1.0 / 3.0) * std::sin(0.6 * k_ * (x + y) + phase_d_));
}

Vec3 Ground::normal(double x, double y) const {
  if (flat()) return Vec3::UnitZ();
  const double a = opts_.undulation_m;
  const double sx = std::sin(k_ * x + phase_x_), cx = std::cos(k_ * x + phase_x_);
  const double sy = std::sin(0.8 * k_ * y + phase_y_), cy = std::cos(0.8 * k_ * y + phase_y_);
  const double cd = std::cos(0.6 * k_ * (x + y) + phase_d_);
  const double dhdx = a * ((2.0 / 3.0) * k_ * cx * cy + (1.0 / 3.0) * 0.6 * k_ * cd);
  const double dhdy = a * (-(2.0 / 3.0) * 0.8 * k_ * sx * sy + (1.0 / 3.0) * 0.6 * k_ * cd);
  return Vec3(-dhdx, -dhdy, 1).normalized();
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
  // March through the band |z| <= A where the surface can be. f(t) = height above the
  // surface changes at most L per metre along the ray, so a step of f / L cannot cross it
  // (Hart, "Sphere tracing", The Visual Computer 1996); the crossing is then bisected.
  const double a = opts_.undulation_m;
  auto f = [&](double t) {
    const Vec3 p = o + t * d;
    return p.z() - height(p.x(), p.y());
  };
  if (f(0) <= 0) return std::nullopt;  // starts below the ground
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
  const double lipschitz = std::abs(d.z()) + max_slope_ * std::hypot(d.x(), d.y());
  double prev = t0, t = t0, ft = f(t0);
  for (int i = 0; i < kMaxSteps && ft > 0; ++i) {
    if (t >= t1) return std::nullopt;
    prev = t;
    t = std::min(t1, t + std::max(ft / lipschitz, kMinStepM));
    ft = f(t);
  }
  if (ft > 0) return std::nullopt;  // gave up: a ray skimming the surface for kilometres
  double lo = prev, hi = t;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? lo : hi) = mid;
  }
  const Vec3 p = o + hi * d;
  return SurfaceHit{hi, normal(p.x(), p.y())};
}

}  // namespace thicket::world
