// Each forest's own appearance (issue 14, part 2): bark, foliage and ground colours, bark and
// leaf texture scales, the texture seed and the haze distance drawn from the forest's seed
// around the illumination preset's palette, so that no single colour, texture scale or haze
// level is a depth or class cue shared by every forest (a domain randomisation in the sense of
// Tobin et al., "Domain randomization for transferring deep neural networks from simulation
// to the real world", IROS 2017).
#pragma once

#include <cstdint>
#include <string>

#include "thicket/render/illumination.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::render {

struct AppearanceOptions {
  bool vary = false;                  // draw each forest's appearance (false: the preset's)
  double colour_spread = 0.25;        // log brightness of each colour: uniform in [-s, s]
  double hue_spread = 0.12;           // and of each of its channels, on top: [-s, s]
  double texture_scale_spread = 0.4;  // bark and leaf texture scales: exp(U(-s, s))
  double haze_spread = 0.5;           // haze distance times exp(U(-s, s))
};

void describe(core::ConfigSchema& schema, const std::string& prefix, AppearanceOptions& opts);

struct ForestAppearance {
  Vec3 bark_tint = Vec3::Ones();  // albedo factors, linear RGB
  Vec3 foliage_tint = Vec3::Ones();
  Vec3 ground_tint = Vec3::Ones();
  double bark_scale = 1.0;  // texture frequency factors
  double foliage_scale = 1.0;
  double haze_factor = 1.0;        // of the preset's haze distance
  std::uint32_t texture_salt = 0;  // added to the texture seed
};

// The appearance of the forest of `forest_seed` (the identity when !opts.vary).
ForestAppearance draw_appearance(const AppearanceOptions& opts, std::uint64_t forest_seed);

// `light` with the forest's bark and foliage palette and haze distance.
Illumination with_appearance(const Illumination& light, const ForestAppearance& a);
// `light` whose direct and ambient light carry the ground tint: the ground's colour is
// albedo x light, so this tints the ground alone when it shades the ground alone.
Illumination ground_light(const Illumination& light, const ForestAppearance& a);

}  // namespace thicket::render
