#include "thicket/sim/wind.h"

#include <algorithm>
#include <cmath>

namespace thicket::sim {

void Wind::step(double dt, double airspeed_m_s, core::Rng& rng) {
  if (!(opts_.sigma_m_s > 0) || dt <= 0) return;
  std::normal_distribution<double> unit(0.0, 1.0);
  if (opts_.model != "dryden") {
    const double decay = std::exp(-dt / opts_.correlation_s);
    std::normal_distribution<double> n(0.0, opts_.sigma_m_s * std::sqrt(1 - decay * decay));
    for (int i = 0; i < 3; ++i) gust_[i] = decay * gust_[i] + n(rng);
    return;
  }
  // Frozen turbulence (Taylor's hypothesis): the filters run in the distance the air moves
  // past the vehicle, s = V t, with fixed scale lengths. A filter in time with T = L / V and
  // the state kept as V changes pumps energy in when the airspeed (gusts included) swings: it
  // grew without bound in flight.
  const double v = std::isfinite(airspeed_m_s) ? std::max(airspeed_m_s, 0.5) : 0.5;
  // Longitudinal: first order, an OU process of scale L_u (exact step).
  const double decay = std::exp(-dt * v / opts_.length_m);
  gust_.x() = decay * gust_.x() + opts_.sigma_m_s * std::sqrt(1 - decay * decay) * unit(rng);
  // Lateral and vertical: L^2 z'' + 2 L z' + z = w (' = d/ds, unit white noise in s),
  // y = K (z + sqrt(3) L z') with K = sigma sqrt(L), whose stationary variance is sigma^2.
  const double sigma[2] = {opts_.sigma_m_s, opts_.sigma_m_s * opts_.vertical_sigma_ratio};
  const double length[2] = {opts_.length_m, opts_.vertical_length_m};
  for (int a = 0; a < 2; ++a) {
    const double L = length[a];
    const double ds = std::min(v * dt, 0.1 * L);  // a step well inside the filter's stability
    const double w = unit(rng) / std::sqrt(ds);
    dz_[a] += ds * (w - z_[a] - 2 * L * dz_[a]) / (L * L);
    z_[a] += ds * dz_[a];
    gust_[a + 1] = sigma[a] * std::sqrt(L) * (z_[a] + std::sqrt(3.0) * L * dz_[a]);
  }
}

}  // namespace thicket::sim
