// FlatGround::group8(): eight pixels of flat ground at a time with AVX2, compiled for
// AVX2 per function and used only where the CPU has it. The arithmetic is the SSE2 and scalar
// paths' operation for operation (no fused multiply-add), so all paths give the same image.
#include "flat_ground.h"

#if THICKET_FLAT_GROUND_AVX2
#include <immintrin.h>

#include <cstddef>
#include <cstring>

#include "thicket/render/renderer.h"

#define THICKET_AVX2 __attribute__((target("avx2")))

namespace thicket::render::detail {
namespace {

THICKET_AVX2 inline __m256 lerp8(__m256 a, __m256 b, __m256 w) {
  return _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), w));
}

THICKET_AVX2 inline __m256 channel8(__m256i texels, int shift) {
  const __m256i v = _mm256_srli_epi32(texels, shift);
  return _mm256_cvtepi32_ps(_mm256_and_si256(v, _mm256_set1_epi32(0xFF)));
}

// Texel offsets (in 4-byte texels) of the upper left texels of eight bilinear samples and
// their weights, as detail::bilinear().
THICKET_AVX2 inline __m256i texels8(const GroundTexture::Level& l, __m256 wx, __m256 wy, __m256& fu,
                                    __m256& fv) {
  const __m256 half = _mm256_set1_ps(0.5f);
  const __m256 tu = _mm256_sub_ps(_mm256_mul_ps(wx, _mm256_set1_ps(l.texels_per_m_x)), half);
  const __m256 tv = _mm256_sub_ps(
      _mm256_mul_ps(_mm256_sub_ps(_mm256_setzero_ps(), wy), _mm256_set1_ps(l.texels_per_m_y)),
      half);
  const __m256 fl_u = _mm256_floor_ps(tu), fl_v = _mm256_floor_ps(tv);
  fu = _mm256_sub_ps(tu, fl_u);
  fv = _mm256_sub_ps(tv, fl_v);
  const __m256i c0 = _mm256_and_si256(_mm256_cvttps_epi32(fl_u), _mm256_set1_epi32(l.mask_x));
  const __m256i r0 = _mm256_and_si256(_mm256_cvttps_epi32(fl_v), _mm256_set1_epi32(l.mask_y));
  return _mm256_add_epi32(
      c0, _mm256_mullo_epi32(r0, _mm256_set1_epi32(static_cast<int>(l.stride / 4))));
}

// Eight pairs of 4-byte values, at base + 4 offset[k] and the 4 bytes after, as two vectors:
// the first and the second of each pair. (Loads of pairs beat gathers on many CPUs.)
THICKET_AVX2 inline void pairs8(const uchar* base, const int offset[8], __m256& first,
                                __m256& second) {
  auto at = [&](int k) {
    return reinterpret_cast<const __m64*>(base + 4 * static_cast<std::ptrdiff_t>(offset[k]));
  };
  const __m128 a = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), at(0)), at(1));
  const __m128 b = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), at(2)), at(3));
  const __m128 c = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), at(4)), at(5));
  const __m128 d = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), at(6)), at(7));
  const __m256 ac = _mm256_insertf128_ps(_mm256_castps128_ps256(a), c, 1);
  const __m256 bd = _mm256_insertf128_ps(_mm256_castps128_ps256(b), d, 1);
  first = _mm256_shuffle_ps(ac, bd, _MM_SHUFFLE(2, 0, 2, 0));
  second = _mm256_shuffle_ps(ac, bd, _MM_SHUFFLE(3, 1, 3, 1));
}

}  // namespace

THICKET_AVX2 int FlatGround::run8(const Row& r, int u0, int u, int u1, cv::Vec3b* bgr, float* depth,
                                  uchar* cls) {
  const __m256 steps = _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f);
  const __m256 rz = _mm256_set1_ps(r.rz), sz = _mm256_set1_ps(sz_), minus_oz = _mm256_set1_ps(-oz_);
  const __m256 xc0 = _mm256_set1_ps(xc0_), ifx = _mm256_set1_ps(inv_fx_);
  const __m256 one = _mm256_set1_ps(1.0f), yc2 = _mm256_set1_ps(r.yc2);
  const __m256 k_foot = _mm256_set1_ps(inv_fx_oz_), near = _mm256_set1_ps(haze_.near_limit());
  const __m256 rx = _mm256_set1_ps(r.rx), sx = _mm256_set1_ps(sx_), ox = _mm256_set1_ps(ox_);
  const __m256 ry = _mm256_set1_ps(r.ry), sy = _mm256_set1_ps(sy_), oy = _mm256_set1_ps(oy_);
  const __m256 haze_scale = _mm256_set1_ps(haze_.scale()),
               haze_steps = _mm256_set1_ps(static_cast<float>(Haze::kSteps));
  const __m256 v255 = _mm256_set1_ps(255.0f);
  const __m256 light[3] = {_mm256_set1_ps(light_[0]), _mm256_set1_ps(light_[1]),
                           _mm256_set1_ps(light_[2])};
  const __m256 haze_rgb[3] = {_mm256_set1_ps(haze_rgb_[0]), _mm256_set1_ps(haze_rgb_[1]),
                              _mm256_set1_ps(haze_rgb_[2])};
  const __m256i to_pixels =
      _mm256_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1, 0, 1, 2, 4, 5, 6, 8,
                       9, 10, 12, 13, 14, -1, -1, -1, -1);
  for (; u < u1; u += 8) {
    const int s = std::max(u0, std::min(u, u1 - 8));  // the last group overlaps
    const __m256 fu = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(s)), steps);
    const __m256 dz = _mm256_add_ps(rz, _mm256_mul_ps(sz, fu));
    const __m256 z = _mm256_div_ps(minus_oz, dz);
    const __m256 xc = _mm256_add_ps(xc0, _mm256_mul_ps(ifx, fu));
    const __m256 n2 = _mm256_add_ps(_mm256_add_ps(one, _mm256_mul_ps(xc, xc)), yc2);
    const __m256 t = _mm256_mul_ps(z, _mm256_sqrt_ps(n2));
    const __m256 foot = _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(z, z), n2), k_foot);
    __m128 m4 = _mm_min_ps(_mm256_castps256_ps128(foot), _mm256_extractf128_ps(foot, 1));
    m4 = _mm_min_ps(m4, _mm_movehl_ps(m4, m4));
    const float foot_min = _mm_cvtss_f32(_mm_min_ss(m4, _mm_shuffle_ps(m4, m4, 1)));
    if (!sampler_.fits(foot_min)) set_sampler(foot_min);
    const __m256 ok =
        _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(dz, _mm256_setzero_ps(), _CMP_LT_OQ),
                                    _mm256_cmp_ps(t, near, _CMP_LT_OQ)),
                      _mm256_and_ps(_mm256_cmp_ps(foot, _mm256_set1_ps(foot_lo_), _CMP_GE_OQ),
                                    _mm256_cmp_ps(foot, _mm256_set1_ps(foot_hi_), _CMP_LT_OQ)));
    if (_mm256_movemask_ps(ok) != 0xFF) return u;
    const __m256 wx = _mm256_add_ps(ox, _mm256_mul_ps(z, _mm256_add_ps(rx, _mm256_mul_ps(sx, fu))));
    const __m256 wy = _mm256_add_ps(oy, _mm256_mul_ps(z, _mm256_add_ps(ry, _mm256_mul_ps(sy, fu))));
    _mm256_storeu_ps(depth + s, z);
    const GroundTexture::Level& tl = *sampler_.tex;
    const GroundTexture::Level& ml = *sampler_.mod;
    __m256 tfu, tfv, mfu, mfv;
    const __m256i t_off = texels8(tl, wx, wy, tfu, tfv);
    const __m256i m_off = texels8(ml, wx, wy, mfu, mfv);
    alignas(32) int t_at[8], m_at[8], h_at[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(t_at), t_off);
    _mm256_store_si256(reinterpret_cast<__m256i*>(m_at), m_off);
    // Modulation, as detail::sample_grey().
    __m256 m00, m01, m10, m11;
    pairs8(ml.data, m_at, m00, m01);
    pairs8(ml.data + ml.stride, m_at, m10, m11);
    const __m256 m = lerp8(lerp8(m00, m01, mfu), lerp8(m10, m11, mfu), mfv);
    // Haze::keep().
    const __m256 x = _mm256_min_ps(_mm256_mul_ps(t, haze_scale), haze_steps);
    const __m256i xi = _mm256_cvttps_epi32(x);
    _mm256_store_si256(reinterpret_cast<__m256i*>(h_at), xi);
    __m256 e0, e1;
    pairs8(reinterpret_cast<const uchar*>(haze_.table()), h_at, e0, e1);
    const __m256 keep = lerp8(e0, e1, _mm256_sub_ps(x, _mm256_cvtepi32_ps(xi)));
    const __m256 away = _mm256_sub_ps(_mm256_set1_ps(1.0f), keep);
    // Texture, as GroundTexture::albedo_bgr(), and the colour, as shade().
    __m256 p00, p01, p10, p11;
    pairs8(tl.data, t_at, p00, p01);
    pairs8(tl.data + tl.stride, t_at, p10, p11);
    const __m256i q00 = _mm256_castps_si256(p00), q01 = _mm256_castps_si256(p01),
                  q10 = _mm256_castps_si256(p10), q11 = _mm256_castps_si256(p11);
    __m256i packed = _mm256_setzero_si256();
    for (int ch = 0; ch < 3; ++ch) {
      const int shift = 8 * ch;
      const __m256 top = lerp8(channel8(q00, shift), channel8(q01, shift), tfu);
      const __m256 bottom = lerp8(channel8(q10, shift), channel8(q11, shift), tfu);
      const __m256 albedo = _mm256_mul_ps(lerp8(top, bottom, tfv), m);
      const __m256 lit = _mm256_mul_ps(_mm256_mul_ps(albedo, light[ch]), keep);
      const __m256 value = _mm256_min_ps(
          v255, _mm256_mul_ps(v255, _mm256_add_ps(lit, _mm256_mul_ps(haze_rgb[ch], away))));
      packed = _mm256_or_si256(packed, _mm256_slli_epi32(_mm256_cvttps_epi32(value), shift));
    }
    // BGR0 words to three-byte pixels, twelve bytes per half; nothing past the eighth pixel.
    const __m256i compact = _mm256_shuffle_epi8(packed, to_pixels);
    uchar* out = reinterpret_cast<uchar*>(bgr + s);
    const __m128i high = _mm256_extracti128_si256(compact, 1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm256_castsi256_si128(compact));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + 12), high);
    const int tail = _mm_cvtsi128_si32(_mm_srli_si128(high, 8));
    std::memcpy(out + 20, &tail, 4);
    std::memset(cls + s, static_cast<int>(PixelClass::kGround), 8);
  }
  return u1;
}

}  // namespace thicket::render::detail
#endif
