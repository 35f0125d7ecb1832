// Sky, haze and colour output shared by the renderer's pixel paths.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>

#include "thicket/render/illumination.h"

namespace thicket::render::detail {

// Sky colour in direction d: a gradient from the horizon to the zenith, a sun disc and glow.
inline Vec3 sky_color(const Illumination& light, const Vec3& d) {
  const double e = std::max(0.0, d.z());
  const Vec3 c =
      light.sky_horizon_rgb + (light.sky_zenith_rgb - light.sky_horizon_rgb) * std::sqrt(e);
  const double g = std::max(0.0, d.dot(light.sun_dir_world));
  const double g2 = g * g, g4 = g2 * g2, g8 = g4 * g4;
  double g512 = g8;
  for (int i = 0; i < 6; ++i) g512 *= g512;  // g^512
  return c + light.sun_rgb * (0.25 * g8 + 4.0 * g512);
}

// Aerial perspective: a surface at distance t keeps exp(-t / haze_distance) of its colour and
// takes the rest from the horizon sky; in the last quarter of the range it fades into the
// sky of its direction, so that the range limit leaves no edge. exp() is tabulated.
class Haze {
 public:
  static constexpr int kSteps = 1024;

  Haze(const Illumination& light, double range_m) : light_(light), range_(range_m) {
    for (int i = 0; i <= kSteps + 1; ++i) {
      table_[static_cast<std::size_t>(i)] =
          static_cast<float>(std::exp(-range_m * i / kSteps / light.haze_distance_m));
    }
    scale_ = static_cast<float>(kSteps / range_m);
    near_limit_ = static_cast<float>(0.75 * range_m);
  }
  // Share of the surface colour kept at distance t (t < range).
  float keep(float t) const {
    const float x = std::min(t * scale_, static_cast<float>(kSteps));
    const auto i = static_cast<std::size_t>(x);
    return table_[i] + (table_[i + 1] - table_[i]) * (x - static_cast<float>(i));
  }
  // keep(t) is table()[i] + (table()[i + 1] - table()[i]) * (x - i) for x = min(t * scale(),
  // kSteps) and i = floor(x).
  const float* table() const { return table_.data(); }
  float scale() const { return scale_; }
  // Nearer than this, no fade into the sky: apply() is keep() and the horizon colour only.
  float near_limit() const { return near_limit_; }
  Vec3 apply(const Vec3& rgb, double t, const Vec3& d) const {
    const double k = keep(static_cast<float>(t));
    const Vec3 hazed = rgb * k + light_.sky_horizon_rgb * (1 - k);
    if (t < near_limit_) return hazed;
    const double fade = std::clamp((range_ - t) / (0.25 * range_), 0.0, 1.0);
    return hazed * fade + sky_color(light_, d) * (1 - fade);
  }

 private:
  const Illumination& light_;
  double range_;
  float scale_, near_limit_;
  std::array<float, kSteps + 2> table_{};
};

// 0..1 to 0..255, truncated (std::clamp's result, without its branches).
inline uchar to_u8(double x) {
  return static_cast<uchar>(std::min(std::max(x * 255.0, 0.0), 255.0));
}

inline cv::Vec3b to_bgr8(const Vec3& rgb) {
  return cv::Vec3b(to_u8(rgb.z()), to_u8(rgb.y()), to_u8(rgb.x()));
}

}  // namespace thicket::render::detail
