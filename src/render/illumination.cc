#include "thicket/render/illumination.h"

#include <cmath>

#include "thicket/core/errors.h"

namespace thicket::render {
namespace {

Vec3 sun_from(double azimuth_deg, double elevation_deg) {
  const double az = core::deg_to_rad(azimuth_deg), el = core::deg_to_rad(elevation_deg);
  return Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
}

}  // namespace

const std::vector<std::string>& illumination_names() {
  static const std::vector<std::string> names{"summer", "winter", "overcast", "low-sun"};
  return names;
}

Illumination illumination_preset(const std::string& name) {
  Illumination s;
  s.name = name;
  s.sun_dir_world = sun_from(35, 55);
  s.sun_rgb = Vec3(1.0, 0.96, 0.88);
  s.ambient_rgb = Vec3(0.42, 0.46, 0.52);
  s.sky_zenith_rgb = Vec3(0.30, 0.50, 0.85);
  s.sky_horizon_rgb = Vec3(0.72, 0.80, 0.90);
  s.haze_distance_m = 45;
  s.bark_rgb = Vec3(0.36, 0.27, 0.20);
  s.foliage_rgb = Vec3(0.18, 0.38, 0.12);
  s.ground_a_rgb = Vec3(0.42, 0.33, 0.20);
  s.ground_b_rgb = Vec3(0.25, 0.30, 0.14);
  s.bare_trees = false;
  if (name == "summer") return s;
  if (name == "winter") {
    s.sun_dir_world = sun_from(20, 25);
    s.sun_rgb = Vec3(0.95, 0.95, 0.95);
    s.ambient_rgb = Vec3(0.55, 0.58, 0.65);
    s.sky_zenith_rgb = Vec3(0.55, 0.62, 0.75);
    s.sky_horizon_rgb = Vec3(0.82, 0.85, 0.88);
    s.haze_distance_m = 35;
    s.bark_rgb = Vec3(0.28, 0.24, 0.21);
    s.foliage_rgb = Vec3(0.16, 0.24, 0.14);  // evergreen undergrowth
    s.ground_a_rgb = Vec3(0.93, 0.94, 0.96);
    s.ground_b_rgb = Vec3(0.74, 0.78, 0.86);
    s.bare_trees = true;
    return s;
  }
  if (name == "overcast") {
    s.sun_rgb = Vec3(0.12, 0.12, 0.12);
    s.ambient_rgb = Vec3(0.85, 0.86, 0.88);
    s.sky_zenith_rgb = Vec3(0.70, 0.71, 0.73);
    s.sky_horizon_rgb = Vec3(0.80, 0.81, 0.82);
    s.haze_distance_m = 30;
    return s;
  }
  if (name == "low-sun") {
    s.sun_dir_world = sun_from(-10, 8);  // low, nearly ahead: back-lit trunks and flare
    s.sun_rgb = Vec3(1.6, 1.15, 0.75);
    s.ambient_rgb = Vec3(0.30, 0.28, 0.32);
    s.sky_zenith_rgb = Vec3(0.32, 0.42, 0.70);
    s.sky_horizon_rgb = Vec3(0.95, 0.75, 0.55);
    s.haze_distance_m = 40;
    return s;
  }
  std::string known;
  for (const auto& n : illumination_names()) known += (known.empty() ? "" : ", ") + n;
  throw core::InputError("unknown illumination '" + name + "' (known: " + known + ")");
}

}  // namespace thicket::render
