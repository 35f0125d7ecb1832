#include "thicket/render/appearance.h"

#include <cmath>
#include <random>

#include "thicket/core/config.h"
#include "thicket/core/random.h"

namespace thicket::render {

void describe(core::ConfigSchema& s, const std::string& p, AppearanceOptions& o) {
  s.add(p + ".vary", &o.vary, "",
        "draw each forest's bark, foliage and ground colours, texture scales and haze from its "
        "seed (false: the illumination preset's for every forest)");
  s.add(p + ".colour_spread", &o.colour_spread, "",
        "log brightness of each colour is the preset's plus U(-s, s)")
      .min(0)
      .max(1);
  s.add(p + ".hue_spread", &o.hue_spread, "", "... and each channel's, on top: U(-s, s)")
      .min(0)
      .max(1);
  s.add(p + ".texture_scale_spread", &o.texture_scale_spread, "",
        "bark and leaf texture scales are exp(U(-s, s))")
      .min(0)
      .max(1.5);
  s.add(p + ".haze_spread", &o.haze_spread, "", "haze distance is the preset's times exp(U(-s, s))")
      .min(0)
      .max(1.5);
}

ForestAppearance draw_appearance(const AppearanceOptions& o, std::uint64_t forest_seed) {
  ForestAppearance a;
  if (!o.vary) return a;
  core::Rng rng(core::hash_combine(forest_seed, 0xa0761d6478bd642fULL));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto tint = [&] {
    const double b = o.colour_spread * u(rng);
    Vec3 t;
    for (int k = 0; k < 3; ++k) t[k] = std::exp(b + o.hue_spread * u(rng));
    return t;
  };
  a.bark_tint = tint();
  a.foliage_tint = tint();
  a.ground_tint = tint();
  a.bark_scale = std::exp(o.texture_scale_spread * u(rng));
  a.foliage_scale = std::exp(o.texture_scale_spread * u(rng));
  a.haze_factor = std::exp(o.haze_spread * u(rng));
  a.texture_salt = static_cast<std::uint32_t>(rng() & 0xFFFFu) * 16u;  // seeds stay apart
  return a;
}

Illumination with_appearance(const Illumination& light, const ForestAppearance& a) {
  Illumination l = light;
  l.bark_rgb = light.bark_rgb.cwiseProduct(a.bark_tint).cwiseMin(1.0);
  l.foliage_rgb = light.foliage_rgb.cwiseProduct(a.foliage_tint).cwiseMin(1.0);
  l.haze_distance_m = light.haze_distance_m * a.haze_factor;
  return l;
}

Illumination ground_light(const Illumination& light, const ForestAppearance& a) {
  Illumination l = light;
  l.sun_rgb = light.sun_rgb.cwiseProduct(a.ground_tint);
  l.ambient_rgb = light.ambient_rgb.cwiseProduct(a.ground_tint);
  return l;
}

}  // namespace thicket::render
