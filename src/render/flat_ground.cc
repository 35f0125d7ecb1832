#include "flat_ground.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "thicket/render/renderer.h"

namespace thicket::render::detail {

FlatGround::FlatGround(const GroundTexture& texture, const Haze& haze, const Illumination& light,
                       const core::PinholeIntrinsics& K, const core::Pose& T_world_camera,
                       double range_m)
    : texture_(texture),
      haze_(haze),
      K_(K),
      R_(T_world_camera.linear()),
      step_(R_.col(0) / K.fx_px) {
  const core::Vec3 o = T_world_camera.translation();
  ox_ = static_cast<float>(o.x()), oy_ = static_cast<float>(o.y()), oz_ = static_cast<float>(o.z());
  sx_ = static_cast<float>(step_.x()), sy_ = static_cast<float>(step_.y()),
  sz_ = static_cast<float>(step_.z());
  xc0_ = static_cast<float>((0.5 - K.cx_px) / K.fx_px);
  inv_fx_ = static_cast<float>(1.0 / K.fx_px);
  inv_fx_oz_ = static_cast<float>(1.0 / (K.fx_px * o.z()));
  range_ = static_cast<float>(range_m);
  // Flat ground faces straight up: one Lambert term for all of it.
  light_rgb_ = light.ambient_rgb + light.sun_rgb * std::max(0.0, light.sun_dir_world.z());
  for (int k = 0; k < 3; ++k) {
    light_[k] = static_cast<float>(light_rgb_[2 - k]);
    haze_rgb_[k] = static_cast<float>(light.sky_horizon_rgb[2 - k]);
  }
  light_[3] = haze_rgb_[3] = 0;
#if THICKET_FLAT_GROUND_AVX2
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  avx2_ = has_avx2;
#endif
}

const FlatGround::Row& FlatGround::row(int v) {
  if (v == row_v_) return row_;
  const double yc = (v + 0.5 - K_.cy_px) / K_.fy_px;
  row_.start = R_ * core::Vec3((0.5 - K_.cx_px) / K_.fx_px, yc, 1.0);
  row_.rx = static_cast<float>(row_.start.x()), row_.ry = static_cast<float>(row_.start.y()),
  row_.rz = static_cast<float>(row_.start.z());
  row_.yc2 = static_cast<float>(yc * yc);
  row_v_ = v;
  return row_;
}

void FlatGround::shade(const Row& r, int u, float x, float y, float t, cv::Vec3b* bgr) const {
  float a[3];
  GroundTexture::albedo_bgr(sampler_, x, y, a);
  if (t < haze_.near_limit()) {
    const float keep = haze_.keep(t), away = 1.0f - keep;
    uchar out[3];
    for (int k = 0; k < 3; ++k) {
      out[k] = static_cast<uchar>(
          std::min(255.0f, 255.0f * (a[k] * light_[k] * keep + haze_rgb_[k] * away)));
    }
    *bgr = cv::Vec3b(out[0], out[1], out[2]);
    return;
  }
  const Vec3 d = (r.start + static_cast<double>(u) * step_).normalized();
  *bgr = to_bgr8(haze_.apply(Vec3(a[2], a[1], a[0]).cwiseProduct(light_rgb_), t, d));
}

namespace {

// The least float f with f >= x (so that for a float y, y >= x exactly when y >= f).
float float_at_or_above(double x) {
  if (!(x < 3e38)) return INFINITY;
  const auto f = static_cast<float>(x);
  return static_cast<double>(f) < x ? std::nextafter(f, INFINITY) : f;
}

}  // namespace

void FlatGround::set_sampler(double footprint_m) {
  sampler_ = texture_.sampler(footprint_m);
  // For float footprints y: y >= foot_lo_m exactly when y >= foot_lo_, likewise below hi.
  foot_lo_ = float_at_or_above(sampler_.foot_lo_m);
  foot_hi_ = float_at_or_above(sampler_.foot_hi_m);
  // shade4() finds texels by 16-bit row and column products.
  auto fits16 = [](const GroundTexture::Level& l) {
    return l.stride % 4 == 0 && l.stride / 4 < 32768 && l.mask_x < 32767 && l.mask_y < 32768;
  };
  simd_levels_ = fits16(*sampler_.tex) && fits16(*sampler_.mod);
}

#if defined(__SSE2__)
namespace {

// detail::fast_floor() of four floats.
inline __m128i floor4(__m128 x) {
  const __m128i i = _mm_cvttps_epi32(x);
  return _mm_add_epi32(i, _mm_castps_si128(_mm_cmplt_ps(x, _mm_cvtepi32_ps(i))));
}

// Texel offsets (in 4-byte texels from the level's data) of the upper left texels of four
// bilinear samples, and their weights, as detail::bilinear().
inline void texels4(const GroundTexture::Level& l, __m128 wx, __m128 wy, int offset[4], __m128& fu,
                    __m128& fv) {
  const __m128 half = _mm_set1_ps(0.5f);
  const __m128 tu = _mm_sub_ps(_mm_mul_ps(wx, _mm_set1_ps(l.texels_per_m_x)), half);
  const __m128 tv =
      _mm_sub_ps(_mm_mul_ps(_mm_sub_ps(_mm_setzero_ps(), wy), _mm_set1_ps(l.texels_per_m_y)), half);
  const __m128i iu = floor4(tu), iv = floor4(tv);
  fu = _mm_sub_ps(tu, _mm_cvtepi32_ps(iu));
  fv = _mm_sub_ps(tv, _mm_cvtepi32_ps(iv));
  const __m128i c0 = _mm_and_si128(iu, _mm_set1_epi32(l.mask_x));
  const __m128i r0 = _mm_and_si128(iv, _mm_set1_epi32(l.mask_y));
  // c0 * 1 + r0 * (texels per row) in one multiply-add of 16-bit halves.
  const __m128i pairs = _mm_or_si128(c0, _mm_slli_epi32(r0, 16));
  const auto row = static_cast<int>(l.stride / 4);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(offset),
                   _mm_madd_epi16(pairs, _mm_set1_epi32(1 | (row << 16))));
}

// Four pairs of 4-byte texels (at p[k] and p[k] + 4) as two vectors: first and second of each.
inline void pairs4(const uchar* const p[4], __m128& first, __m128& second) {
  const __m128 a =
      _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p[0])),
                   reinterpret_cast<const __m64*>(p[1]));
  const __m128 b =
      _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(p[2])),
                   reinterpret_cast<const __m64*>(p[3]));
  first = _mm_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0));
  second = _mm_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1));
}

inline __m128 lerp4(__m128 a, __m128 b, __m128 w) {
  return _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), w));
}

inline __m128 channel4(__m128 texels, int shift) {
  const __m128i v = _mm_srli_epi32(_mm_castps_si128(texels), shift);
  return _mm_cvtepi32_ps(_mm_and_si128(v, _mm_set1_epi32(0xFF)));
}

}  // namespace

void FlatGround::shade4(__m128 wx, __m128 wy, __m128 t, cv::Vec3b* bgr, bool last) const {
  const GroundTexture::Level& tl = *sampler_.tex;
  const GroundTexture::Level& ml = *sampler_.mod;
  alignas(16) int t_off[4], m_off[4];
  __m128 tfu, tfv, mfu, mfv;
  texels4(tl, wx, wy, t_off, tfu, tfv);
  texels4(ml, wx, wy, m_off, mfu, mfv);
  // Modulation, as detail::sample_grey().
  const uchar* mp0[4];
  const uchar* mp1[4];
  for (int k = 0; k < 4; ++k) {
    mp0[k] = ml.data + 4 * static_cast<std::size_t>(m_off[k]), mp1[k] = mp0[k] + ml.stride;
  }
  __m128 m00, m01, m10, m11;
  pairs4(mp0, m00, m01);
  pairs4(mp1, m10, m11);
  const __m128 m_top = lerp4(m00, m01, mfu), m_bottom = lerp4(m10, m11, mfu);
  const __m128 m = lerp4(m_top, m_bottom, mfv);
  // Haze::keep().
  const __m128 x = _mm_min_ps(_mm_mul_ps(t, _mm_set1_ps(haze_.scale())),
                              _mm_set1_ps(static_cast<float>(Haze::kSteps)));
  const __m128i xi = _mm_cvttps_epi32(x);
  alignas(16) int idx[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(idx), xi);
  const float* table = haze_.table();
  const uchar* hp[4];
  for (int k = 0; k < 4; ++k) hp[k] = reinterpret_cast<const uchar*>(table + idx[k]);
  __m128 e0, e1;
  pairs4(hp, e0, e1);
  const __m128 keep = lerp4(e0, e1, _mm_sub_ps(x, _mm_cvtepi32_ps(xi)));
  const __m128 away = _mm_sub_ps(_mm_set1_ps(1.0f), keep);
  // Texture, as GroundTexture::albedo_bgr(), and the colour, as shade().
  const uchar* tp0[4];
  const uchar* tp1[4];
  for (int k = 0; k < 4; ++k) {
    tp0[k] = tl.data + 4 * static_cast<std::size_t>(t_off[k]), tp1[k] = tp0[k] + tl.stride;
  }
  __m128 q00, q01, q10, q11;
  pairs4(tp0, q00, q01);
  pairs4(tp1, q10, q11);
  const __m128 v255 = _mm_set1_ps(255.0f);
  __m128i packed = _mm_setzero_si128();
  for (int ch = 0; ch < 3; ++ch) {
    const int shift = 8 * ch;
    const __m128 top = lerp4(channel4(q00, shift), channel4(q01, shift), tfu);
    const __m128 bottom = lerp4(channel4(q10, shift), channel4(q11, shift), tfu);
    const __m128 albedo = _mm_mul_ps(lerp4(top, bottom, tfv), m);
    const __m128 lit = _mm_mul_ps(_mm_mul_ps(albedo, _mm_set1_ps(light_[ch])), keep);
    const __m128 value = _mm_min_ps(
        v255, _mm_mul_ps(v255, _mm_add_ps(lit, _mm_mul_ps(_mm_set1_ps(haze_rgb_[ch]), away))));
    packed = _mm_or_si128(packed, _mm_slli_epi32(_mm_cvttps_epi32(value), shift));
  }
  // Four BGR0 words into three-byte pixels; the last must not write past its pixel.
  alignas(16) std::uint32_t words[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(words), packed);
  uchar* out = reinterpret_cast<uchar*>(bgr);
  std::memcpy(out, &words[0], 4);
  std::memcpy(out + 3, &words[1], 4);
  std::memcpy(out + 6, &words[2], 4);
  if (last) {
    std::memcpy(out + 9, &words[3], 3);
  } else {
    std::memcpy(out + 9, &words[3], 4);
  }
}
#endif

bool FlatGround::pixel(const Row& r, int u, cv::Vec3b* bgr, float* depth, uchar* cls) {
  const auto fu = static_cast<float>(u);
  const float dz = r.rz + sz_ * fu;
  const float z = -oz_ / dz;  // depth along the optical axis
  const float xc = xc0_ + inv_fx_ * fu;
  const float n2 = 1.0f + xc * xc + r.yc2;
  const float t = z * std::sqrt(n2);
  if (!(dz < 0 && t < range_)) return false;
  const float foot = z * z * n2 * inv_fx_oz_;  // t / (fx cos(incidence))
  if (!sampler_.fits(foot)) set_sampler(foot);
  shade(r, u, ox_ + z * (r.rx + sx_ * fu), oy_ + z * (r.ry + sy_ * fu), t, bgr + u);
  depth[u] = z;
  cls[u] = static_cast<uchar>(PixelClass::kGround);
  return true;
}

bool FlatGround::pixel(int u, int v, cv::Vec3b* bgr, float* depth, uchar* cls) {
  return pixel(row(v), u, bgr - u, depth - u, cls - u);
}

#if defined(__SSE2__)
bool FlatGround::group4(const Row& r, int u, bool last, cv::Vec3b* bgr, float* depth, uchar* cls) {
  const __m128 fu = _mm_setr_ps(static_cast<float>(u), static_cast<float>(u + 1),
                                static_cast<float>(u + 2), static_cast<float>(u + 3));
  const __m128 dz = _mm_add_ps(_mm_set1_ps(r.rz), _mm_mul_ps(_mm_set1_ps(sz_), fu));
  const __m128 z = _mm_div_ps(_mm_set1_ps(-oz_), dz);
  const __m128 xc = _mm_add_ps(_mm_set1_ps(xc0_), _mm_mul_ps(_mm_set1_ps(inv_fx_), fu));
  const __m128 n2 =
      _mm_add_ps(_mm_add_ps(_mm_set1_ps(1.0f), _mm_mul_ps(xc, xc)), _mm_set1_ps(r.yc2));
  const __m128 t = _mm_mul_ps(z, _mm_sqrt_ps(n2));
  const __m128 foot = _mm_mul_ps(_mm_mul_ps(_mm_mul_ps(z, z), n2), _mm_set1_ps(inv_fx_oz_));
  const __m128 half_min = _mm_min_ps(foot, _mm_movehl_ps(foot, foot));
  const float foot_min = _mm_cvtss_f32(
      _mm_min_ss(half_min, _mm_shuffle_ps(half_min, half_min, _MM_SHUFFLE(1, 1, 1, 1))));
  if (!sampler_.fits(foot_min)) set_sampler(foot_min);
  const __m128 ok = _mm_and_ps(_mm_and_ps(_mm_cmplt_ps(dz, _mm_setzero_ps()),
                                          _mm_cmplt_ps(t, _mm_set1_ps(haze_.near_limit()))),
                               _mm_and_ps(_mm_cmpge_ps(foot, _mm_set1_ps(foot_lo_)),
                                          _mm_cmplt_ps(foot, _mm_set1_ps(foot_hi_))));
  // Mixed levels, far haze or a miss: for pixel() one at a time.
  if (_mm_movemask_ps(ok) != 0xF || !simd_levels_) return false;
  const __m128 wx =
      _mm_add_ps(_mm_set1_ps(ox_),
                 _mm_mul_ps(z, _mm_add_ps(_mm_set1_ps(r.rx), _mm_mul_ps(_mm_set1_ps(sx_), fu))));
  const __m128 wy =
      _mm_add_ps(_mm_set1_ps(oy_),
                 _mm_mul_ps(z, _mm_add_ps(_mm_set1_ps(r.ry), _mm_mul_ps(_mm_set1_ps(sy_), fu))));
  _mm_storeu_ps(depth + u, z);
  shade4(wx, wy, t, bgr + u, last);
  std::memset(cls + u, static_cast<int>(PixelClass::kGround), 4);
  return true;
}
#endif

int FlatGround::run(int v, int u0, int u1, cv::Vec3b* bgr, float* depth, uchar* cls, int* missed) {
  const Row& r = row(v);
  int n_missed = 0;
  // Groups of pixels where they all see the ground alike; the last group of a run overlaps
  // the one before (shading a pixel twice gives the same result).
  for (int u = u0; u < u1;) {
#if THICKET_FLAT_GROUND_AVX2
    if (avx2_ && u1 - u0 >= 8) {
      u = run8(r, u0, u, u1, bgr, depth, cls);
      if (u == u1) break;
    }
#endif
#if defined(__SSE2__)
    if (u1 - u0 >= 4) {
      const int s = std::min(u, u1 - 4);
      if (group4(r, s, s + 4 == u1, bgr, depth, cls)) {
        u = s + 4;
        continue;
      }
    }
#endif
    for (const int end = std::min(u1, u + 4); u < end; ++u) {
      if (!pixel(r, u, bgr, depth, cls)) missed[n_missed++] = u;
    }
  }
  return n_missed;
}

}  // namespace thicket::render::detail
