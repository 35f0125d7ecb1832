// The air the quadrotor flies in: a mean wind plus gusts. Gusts are either an
// Ornstein-Uhlenbeck velocity per world axis (`ou`), or the Dryden turbulence model (`dryden`,
// MIL-F-8785C; MIL-HDBK-1797 sec. 3.7): the longitudinal component through
// H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + L_u/V s), the lateral and vertical ones through
// H(s) = sigma sqrt(L / (pi V)) (1 + sqrt(3) L/V s) / (1 + L/V s)^2, driven by white noise, with
// V the airspeed. The filters run in the distance the air moves past the vehicle (frozen
// turbulence, Taylor's hypothesis: s = V t, scales L fixed), so that a changing airspeed
// only changes how fast the vehicle moves through the gust field; their gains are set so that
// each component's stationary std dev is its sigma exactly; the longitudinal axis is world x (the goal direction), lateral y,
// vertical z. The low-altitude ratios of MIL-F-8785C at 10 ft (its floor) are the defaults:
// sigma_w = 0.51 sigma_u, L_w = 3 m against L_u = L_v = 23 m.
#pragma once

#include <string>

#include "thicket/core/geometry.h"
#include "thicket/core/random.h"

namespace thicket::sim {

struct WindOptions {
  std::string model = "ou";           // gusts: ou (per world axis) or dryden
  double sigma_m_s = 0.0;             // horizontal gust std dev (0: no gusts, nothing drawn)
  double correlation_s = 2.0;         // ou: correlation time
  double length_m = 23.0;             // dryden: longitudinal and lateral scale length L_u = L_v
  double vertical_length_m = 3.0;     // dryden: vertical scale length L_w
  double vertical_sigma_ratio = 0.51; // dryden: sigma_w / sigma_u
  core::Vec3 mean_m_s = core::Vec3::Zero();  // mean wind, world frame
};

class Wind {
 public:
  explicit Wind(const WindOptions& opts) : opts_(opts) {}
  // Advances the gusts by dt_s for a vehicle at airspeed_m_s (dryden: floored at 0.5 m/s, the
  // turbulence blown past a hovering vehicle); draws from `rng` only when sigma_m_s > 0.
  void step(double dt_s, double airspeed_m_s, core::Rng& rng);
  core::Vec3 velocity_world_m_s() const { return opts_.mean_m_s + gust_; }
  const core::Vec3& gust_world_m_s() const { return gust_; }

 private:
  WindOptions opts_;
  core::Vec3 gust_ = core::Vec3::Zero();
  // dryden: the second-order filters' states (z and dz/dt) of the lateral and vertical axes.
  double z_[2] = {0, 0}, dz_[2] = {0, 0};
};

}  // namespace thicket::sim
