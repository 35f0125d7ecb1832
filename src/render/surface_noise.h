// The renderer's bark and foliage noise: value_noise2() and value_noise3() of noise.h with
// their lattice hashes four (SSE2) or eight (AVX2, where the CPU has it) at a time. Same
// operations on the same values, so the same results as the scalar functions.
#pragma once

#include <cstdint>

#include "thicket/render/noise.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__SSE2__) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define THICKET_SURFACE_NOISE_AVX2 1
#else
#define THICKET_SURFACE_NOISE_AVX2 0
#endif

namespace thicket::render::detail {

#if defined(__SSE2__)
// lattice_value() of four lattice points whose hash inputs (seed ^ x A ^ y B ^ z C) are h.
inline __m128 lattice_values4(__m128i h) {
  auto mul = [](__m128i a, std::uint32_t k) {
    const __m128i kk = _mm_set1_epi32(static_cast<int>(k));
    const __m128i even = _mm_mul_epu32(a, kk);
    const __m128i odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), kk);
    return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                              _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
  };
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 15));
  h = mul(h, 0x2c1b3c6du);
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 12));
  h = mul(h, 0x297a2d39u);
  h = _mm_xor_si128(h, _mm_srli_epi32(h, 15));
  return _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(h, 8)), _mm_set1_ps(1.0f / 16777216.0f));
}

// Hash inputs of the corners (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1) at height term zc.
inline __m128i corners4(std::int32_t x, std::int32_t y, std::uint32_t zc, std::uint32_t seed) {
  const std::uint32_t x0 = static_cast<std::uint32_t>(x) * 0x8da6b343u,
                      x1 = static_cast<std::uint32_t>(x + 1) * 0x8da6b343u;
  const std::uint32_t y0 = static_cast<std::uint32_t>(y) * 0xd8163841u,
                      y1 = static_cast<std::uint32_t>(y + 1) * 0xd8163841u;
  const __m128i xs = _mm_setr_epi32(static_cast<int>(x0), static_cast<int>(x1),
                                    static_cast<int>(x0), static_cast<int>(x1));
  const __m128i ys = _mm_setr_epi32(static_cast<int>(y0), static_cast<int>(y0),
                                    static_cast<int>(y1), static_cast<int>(y1));
  return _mm_xor_si128(_mm_xor_si128(xs, ys), _mm_set1_epi32(static_cast<int>(seed ^ zc)));
}

// Bilinear steps of two sets of corners [a b c d] (a + (b - a) tx, likewise c d, then across
// by ty), each with its own weights: {first, second}.
inline void bilinear2(__m128 v0, __m128 v1, __m128 tx, __m128 ty, float out[2]) {
  const __m128 p = _mm_shuffle_ps(v0, v1, _MM_SHUFFLE(2, 0, 2, 0));  // a0 c0 a1 c1
  const __m128 q = _mm_shuffle_ps(v0, v1, _MM_SHUFFLE(3, 1, 3, 1));  // b0 d0 b1 d1
  const __m128 r = _mm_add_ps(p, _mm_mul_ps(_mm_sub_ps(q, p), tx));  // ab0 cd0 ab1 cd1
  const __m128 e = _mm_shuffle_ps(r, r, _MM_SHUFFLE(2, 0, 2, 0));    // ab0 ab1
  const __m128 f = _mm_shuffle_ps(r, r, _MM_SHUFFLE(3, 1, 3, 1));    // cd0 cd1
  const __m128 l = _mm_add_ps(e, _mm_mul_ps(_mm_sub_ps(f, e), ty));
  out[0] = _mm_cvtss_f32(l);
  out[1] = _mm_cvtss_f32(_mm_shuffle_ps(l, l, _MM_SHUFFLE(1, 1, 1, 1)));
}
#endif

// value_noise3(x, y, z, seed).
inline float foliage_noise(float x, float y, float z, std::uint32_t seed) {
#if defined(__SSE2__)
  const std::int32_t ix = floor_to_int(x), iy = floor_to_int(y), iz = floor_to_int(z);
  const float tx = smooth(x - static_cast<float>(ix)), ty = smooth(y - static_cast<float>(iy)),
              tz = smooth(z - static_cast<float>(iz));
  const __m128 v0 =
      lattice_values4(corners4(ix, iy, static_cast<std::uint32_t>(iz) * 0xcb1ab31fu, seed));
  const __m128 v1 =
      lattice_values4(corners4(ix, iy, static_cast<std::uint32_t>(iz + 1) * 0xcb1ab31fu, seed));
  float l[2];
  bilinear2(v0, v1, _mm_set1_ps(tx), _mm_set1_ps(ty), l);
  return l[0] + (l[1] - l[0]) * tz;
#else
  return value_noise3(x, y, z, seed);
#endif
}

// a value_noise2(xa, ya, seed_a) + b value_noise2(xb, yb, seed_b).
inline float noise2_pair(float a, float xa, float ya, std::uint32_t seed_a, float b, float xb,
                         float yb, std::uint32_t seed_b) {
#if defined(__SSE2__)
  const std::int32_t ixa = floor_to_int(xa), iya = floor_to_int(ya);
  const std::int32_t ixb = floor_to_int(xb), iyb = floor_to_int(yb);
  const float txa = smooth(xa - static_cast<float>(ixa)),
              tya = smooth(ya - static_cast<float>(iya));
  const float txb = smooth(xb - static_cast<float>(ixb)),
              tyb = smooth(yb - static_cast<float>(iyb));
  const __m128 v0 = lattice_values4(corners4(ixa, iya, 0, seed_a));
  const __m128 v1 = lattice_values4(corners4(ixb, iyb, 0, seed_b));
  float n[2];
  bilinear2(v0, v1, _mm_setr_ps(txa, txa, txb, txb), _mm_setr_ps(tya, tyb, tya, tyb), n);
  return a * n[0] + b * n[1];
#else
  return a * value_noise2(xa, ya, seed_a) + b * value_noise2(xb, yb, seed_b);
#endif
}

#if THICKET_SURFACE_NOISE_AVX2
// The same with eight lattice points at a time (AVX2; surface_noise_avx2.cc).
float foliage_noise_avx2(float x, float y, float z, std::uint32_t seed);
float noise2_pair_avx2(float a, float xa, float ya, std::uint32_t seed_a, float b, float xb,
                       float yb, std::uint32_t seed_b);
#endif

// The functions above, in the fastest form this CPU runs.
struct SurfaceNoise {
  float (*foliage)(float, float, float, std::uint32_t) = foliage_noise;
  float (*pair)(float, float, float, std::uint32_t, float, float, float,
                std::uint32_t) = noise2_pair;
  SurfaceNoise() {
#if THICKET_SURFACE_NOISE_AVX2
    static const bool has_avx2 = __builtin_cpu_supports("avx2");
    if (has_avx2) foliage = foliage_noise_avx2, pair = noise2_pair_avx2;
#endif
  }
};

}  // namespace thicket::render::detail
