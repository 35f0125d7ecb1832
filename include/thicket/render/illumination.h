// Illumination presets: sun, sky, haze and the palettes of bark, foliage and ground.
#pragma once

#include <string>
#include <vector>

#include "thicket/core/geometry.h"

namespace thicket::render {

using core::Vec3;

struct Illumination {
  std::string name;
  Vec3 sun_dir_world;      // unit vector towards the sun
  Vec3 sun_rgb;            // direct light colour (linear, 0..1+)
  Vec3 ambient_rgb;        // sky light on every surface
  Vec3 sky_zenith_rgb;     // sky colour straight up
  Vec3 sky_horizon_rgb;    // sky colour at the horizon (also the haze colour)
  double haze_distance_m;  // distance at which haze takes 63 % of a colour
  Vec3 bark_rgb;           // mean albedo of bark
  Vec3 foliage_rgb;        // mean albedo of leaves
  Vec3 ground_a_rgb;       // ground albedo, first colour (leaf litter or snow)
  Vec3 ground_b_rgb;       // ground albedo, second colour (soil, moss, shadowed snow)
  bool bare_trees;         // crowns are bare (winter)
};

// Presets: summer, winter (snow on the ground, bare trees), overcast, low-sun.
// Throws core::InputError for an unknown name.
Illumination illumination_preset(const std::string& name);
const std::vector<std::string>& illumination_names();

}  // namespace thicket::render
