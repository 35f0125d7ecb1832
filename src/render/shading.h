// Sky, haze and colour output shared by the renderer's pixel paths.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// The colour of a lit surface point nearer than the haze's near limit, in float (SSE2 where
// there is one): albedo (linear RGB) * (ambient + sun * lambert), hazed by keep, to BGR8.
class NearShader {
 public:
  NearShader(const Illumination& light, const Haze& haze) : haze_(haze) {
    for (int k = 0; k < 3; ++k) {  // BGR, then 0
      ambient_[k] = static_cast<float>(light.ambient_rgb[2 - k]);
      sun_[k] = static_cast<float>(light.sun_rgb[2 - k]);
      horizon_[k] = static_cast<float>(light.sky_horizon_rgb[2 - k]);
    }
  }
  // `albedo` as BGR and 0.
  cv::Vec3b operator()(const float albedo[4], float lambert, float t) const {
    const float keep = haze_.keep(t), away = 1.0f - keep;
#if defined(__SSE2__)
    const __m128 light =
        _mm_add_ps(_mm_loadu_ps(ambient_), _mm_mul_ps(_mm_loadu_ps(sun_), _mm_set1_ps(lambert)));
    const __m128 rgb = _mm_mul_ps(_mm_loadu_ps(albedo), light);
    const __m128 hazed = _mm_add_ps(_mm_mul_ps(rgb, _mm_set1_ps(keep)),
                                    _mm_mul_ps(_mm_loadu_ps(horizon_), _mm_set1_ps(away)));
    const __m128 v = _mm_min_ps(
        _mm_max_ps(_mm_mul_ps(hazed, _mm_set1_ps(255.0f)), _mm_setzero_ps()), _mm_set1_ps(255.0f));
    const __m128i i = _mm_cvttps_epi32(v);
    const auto w = static_cast<unsigned>(
        _mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(i, i), _mm_packs_epi32(i, i))));
    return cv::Vec3b(static_cast<uchar>(w), static_cast<uchar>(w >> 8),
                     static_cast<uchar>(w >> 16));
#else
    uchar out[3];
    for (int k = 0; k < 3; ++k) {
      const float rgb = albedo[k] * (ambient_[k] + sun_[k] * lambert);
      const float x = (rgb * keep + horizon_[k] * away) * 255.0f;
      out[k] = static_cast<uchar>(std::min(std::max(x, 0.0f), 255.0f));
    }
    return cv::Vec3b(out[0], out[1], out[2]);
#endif
  }

 private:
  const Haze& haze_;
  float ambient_[4] = {}, sun_[4] = {}, horizon_[4] = {};
};

// 0..1 to 0..255, truncated (std::clamp's result, without its branches).
inline uchar to_u8(double x) {
  return static_cast<uchar>(std::min(std::max(x * 255.0, 0.0), 255.0));
}

inline cv::Vec3b to_bgr8(const Vec3& rgb) {
  return cv::Vec3b(to_u8(rgb.z()), to_u8(rgb.y()), to_u8(rgb.x()));
}

}  // namespace thicket::render::detail
