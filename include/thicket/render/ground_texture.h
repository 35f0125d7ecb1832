// Ground albedo fixed in world coordinates: a baked, tileable leaf-litter (or snow) texture
// or an external image (e.g. a real aerial forest tile) at a given ground sample distance,
// times a slow tileable brightness modulation of another period, so that the ground does not
// visibly repeat. Both are mip-mapped (Williams, "Pyramidal parametrics", SIGGRAPH 1983) so
// that a distant patch of ground is averaged, not aliased. Sizes are powers of two so that
// wrapping is a mask: sampling is on the renderer's hot path.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/render/illumination.h"

namespace thicket::render {

class GroundTexture {
 public:
  // A baked procedural texture in the palette of `light`, `side_px` (a power of two) square
  // at `gsd_m` metres per texel.
  static GroundTexture procedural(const Illumination& light, std::uint32_t seed,
                                  int side_px = 1024, double gsd_m = 0.01);
  // An external colour image, tiled without end, at `gsd_m` metres per pixel (resampled to
  // power-of-two sides, keeping its size on the ground); throws core::InputError naming the
  // file when it cannot be read.
  static GroundTexture from_image(const std::string& path, double gsd_m, std::uint32_t seed);

  struct Level {
    cv::Mat bgr;           // CV_8UC3, power-of-two sides
    float texels_per_m_x;  // along world x (image columns)
    float texels_per_m_y;  // along world -y (image rows)
    int mask_x, mask_y;
  };
  // The texture and modulation levels for one pixel footprint.
  struct Sampler {
    const Level* tex;
    const Level* mod;
  };
  Sampler sampler(double footprint_m) const;

  // Albedo (linear RGB 0..1) at world (x, y) for a pixel footprint of `footprint_m`.
  Vec3 albedo(double x_m, double y_m, double footprint_m) const;
  // As albedo(), with the levels chosen once (for a run of pixels); BGR order.
  static void albedo_bgr(const Sampler& s, float x_m, float y_m, float bgr[3]);

 private:
  GroundTexture(const cv::Mat& bgr, double gsd_x_m, double gsd_y_m, std::uint32_t seed);
  static std::vector<Level> pyramid(cv::Mat bgr, double gsd_x_m, double gsd_y_m);

  std::vector<Level> levels_;
  std::vector<Level> modulation_;  // slow brightness variation (grey in all channels)
  float base_gsd_m_;
};

namespace detail {

inline int fast_floor(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// Bilinear sample of a wrapped power-of-two level (texel centres at integer + 0.5).
inline void sample_level(const GroundTexture::Level& l, float x_m, float y_m, float out[3]) {
  const float u = x_m * l.texels_per_m_x - 0.5f, v = -y_m * l.texels_per_m_y - 0.5f;
  const int iu = fast_floor(u), iv = fast_floor(v);
  const float fu = u - static_cast<float>(iu), fv = v - static_cast<float>(iv);
  const int c0 = iu & l.mask_x, c1 = (iu + 1) & l.mask_x, r0 = iv & l.mask_y, r1 = (iv + 1) & l.mask_y;
  const uchar* row0 = l.bgr.ptr<uchar>(r0);
  const uchar* row1 = l.bgr.ptr<uchar>(r1);
  const uchar *a = row0 + 3 * c0, *b = row0 + 3 * c1, *c = row1 + 3 * c0, *d = row1 + 3 * c1;
  for (int k = 0; k < 3; ++k) {
    const float top = a[k] + (b[k] - a[k]) * fu, bottom = c[k] + (d[k] - c[k]) * fu;
    out[k] = top + (bottom - top) * fv;
  }
}

}  // namespace detail

inline void GroundTexture::albedo_bgr(const Sampler& s, float x_m, float y_m, float bgr[3]) {
  float m[3];
  detail::sample_level(*s.tex, x_m, y_m, bgr);
  detail::sample_level(*s.mod, x_m, y_m, m);
  const float k = m[0] * (1.25f / (255.0f * 255.0f));
  bgr[0] *= k, bgr[1] *= k, bgr[2] *= k;
}

}  // namespace thicket::render
