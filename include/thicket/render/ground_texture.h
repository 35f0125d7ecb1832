// Ground albedo fixed in world coordinates: a baked, tileable leaf-litter (or snow) texture
// or an external image (e.g. a real aerial forest tile) at a given ground sample distance,
// times a slow tileable brightness modulation of another period, so that the ground does not
// visibly repeat. Both are mip-mapped (Williams, "Pyramidal parametrics", SIGGRAPH 1983) so
// that a distant patch of ground is averaged, not aliased. Sizes are powers of two so that
// wrapping is a mask: sampling is on the renderer's hot path.
#pragma once

#include <cstddef>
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
  static GroundTexture procedural(const Illumination& light, std::uint32_t seed, int side_px = 1024,
                                  double gsd_m = 0.01);
  // An external colour image, tiled without end, at `gsd_m` metres per pixel (resampled to
  // power-of-two sides of at most kMaxImageSidePx, keeping its size on the ground: a larger
  // image is averaged down, so that memory stays bounded); throws core::InputError naming the
  // file when it cannot be read. `modulate`: times the procedural ground's slow brightness
  // modulation (below), which hides the tile's repetition; false: the image's own texels.
  static GroundTexture from_image(const std::string& path, double gsd_m, std::uint32_t seed,
                                  bool modulate = true);
  // 8192 px: a texture of at most 358 MB with its mip levels (a 1 km NEON tile at 0.1 m is
  // 10,000 px a side; it is kept at 0.122 m per texel).
  static constexpr int kMaxImageSidePx = 8192;

  // Sides of the finest level, in texels.
  cv::Size size_px() const;

  // One mip level: BGRA texels (CV_8UC4) or, for the modulation, scaled grey (CV_32FC1).
  // The image has power-of-two sides plus a copy of its first column and row after the
  // last, so that a texel's right and lower neighbours need no wrapping.
  struct Level {
    cv::Mat image;         // (mask_y + 2) x (mask_x + 2)
    float texels_per_m_x;  // along world x (image columns)
    float texels_per_m_y;  // along world -y (image rows)
    int mask_x, mask_y;
    const uchar* data;   // image.data
    std::size_t stride;  // bytes per image row
  };
  // The texture and modulation levels for one pixel footprint.
  struct Sampler {
    const Level* tex = nullptr;
    const Level* mod = nullptr;
    double foot_lo_m = 0, foot_hi_m = -1;  // footprints for which these are the levels
    bool fits(double footprint_m) const {
      return footprint_m >= foot_lo_m && footprint_m < foot_hi_m;
    }
  };
  Sampler sampler(double footprint_m) const;

  // Albedo (linear RGB 0..1) at world (x, y) for a pixel footprint of `footprint_m`.
  Vec3 albedo(double x_m, double y_m, double footprint_m) const;
  // As albedo(), with the levels chosen once (for a run of pixels); BGR order.
  static void albedo_bgr(const Sampler& s, float x_m, float y_m, float bgr[3]);

 private:
  // modulate false: a modulation of 1 everywhere.
  GroundTexture(const cv::Mat& bgr, double gsd_x_m, double gsd_y_m, std::uint32_t seed,
                bool modulate = true);
  static std::vector<Level> pyramid(cv::Mat image, double gsd_x_m, double gsd_y_m);

  std::vector<Level> levels_;
  std::vector<Level> modulation_;  // slow brightness variation, already times 1 / 255
  float base_gsd_m_;
};

namespace detail {

inline int fast_floor(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// The upper left texel of a bilinear sample of a level (texel centres at integer + 0.5),
// wrapped, and the weights of its right and lower neighbours (which the padding holds).
struct Bilinear {
  int c0, r0;
  float fu, fv;
};
inline Bilinear bilinear(const GroundTexture::Level& l, float x_m, float y_m) {
  const float u = x_m * l.texels_per_m_x - 0.5f, v = -y_m * l.texels_per_m_y - 0.5f;
  const int iu = fast_floor(u), iv = fast_floor(v);
  return {iu & l.mask_x, iv & l.mask_y, u - static_cast<float>(iu), v - static_cast<float>(iv)};
}

inline float sample_grey(const GroundTexture::Level& l, float x_m, float y_m) {
  const Bilinear b = bilinear(l, x_m, y_m);
  const uchar* row0 = l.data + l.stride * static_cast<std::size_t>(b.r0);
  const float* p0 = reinterpret_cast<const float*>(row0) + b.c0;
  const float* p1 = reinterpret_cast<const float*>(row0 + l.stride) + b.c0;
  const float top = p0[0] + (p0[1] - p0[0]) * b.fu;
  const float bottom = p1[0] + (p1[1] - p1[0]) * b.fu;
  return top + (bottom - top) * b.fv;
}

}  // namespace detail

inline void GroundTexture::albedo_bgr(const Sampler& s, float x_m, float y_m, float bgr[3]) {
  const detail::Bilinear b = detail::bilinear(*s.tex, x_m, y_m);
  const uchar* p00 = s.tex->data + s.tex->stride * static_cast<std::size_t>(b.r0) + 4 * b.c0;
  const uchar *p01 = p00 + 4, *p10 = p00 + s.tex->stride, *p11 = p10 + 4;
  const float m = detail::sample_grey(*s.mod, x_m, y_m);
  for (int k = 0; k < 3; ++k) {
    const float top = static_cast<float>(p00[k]) + static_cast<float>(p01[k] - p00[k]) * b.fu;
    const float bottom = static_cast<float>(p10[k]) + static_cast<float>(p11[k] - p10[k]) * b.fu;
    bgr[k] = (top + (bottom - top) * b.fv) * m;
  }
}

}  // namespace thicket::render
