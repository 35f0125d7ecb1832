// foliage_noise() and noise2_pair() with the eight lattice hashes in one AVX2 vector,
// compiled for AVX2 per function and called only where the CPU has it.
#include "surface_noise.h"

#if THICKET_SURFACE_NOISE_AVX2
#include <immintrin.h>

#define THICKET_AVX2 __attribute__((target("avx2")))

namespace thicket::render::detail {
namespace {

// lattice_value() of eight lattice points (x, y, z) under their seeds.
THICKET_AVX2 inline __m256 lattice_values8(__m256i x, __m256i y, __m256i z, __m256i seed) {
  __m256i h = _mm256_xor_si256(
      _mm256_xor_si256(seed,
                       _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x8da6b343u)))),
      _mm256_xor_si256(_mm256_mullo_epi32(y, _mm256_set1_epi32(static_cast<int>(0xd8163841u))),
                       _mm256_mullo_epi32(z, _mm256_set1_epi32(static_cast<int>(0xcb1ab31fu)))));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 15));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(static_cast<int>(0x2c1b3c6du)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 12));
  h = _mm256_mullo_epi32(h, _mm256_set1_epi32(static_cast<int>(0x297a2d39u)));
  h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 15));
  return _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(h, 8)),
                       _mm256_set1_ps(1.0f / 16777216.0f));
}

// floor_to_int() of four floats and smooth() of their fractions.
THICKET_AVX2 inline __m256i floor_and_weights(__m128 p, __m128& weights) {
  const __m128 fl = _mm_floor_ps(p);
  const __m128 f = _mm_sub_ps(p, fl);
  weights =
      _mm_mul_ps(_mm_mul_ps(f, f), _mm_sub_ps(_mm_set1_ps(3.0f), _mm_mul_ps(_mm_set1_ps(2.0f), f)));
  return _mm256_castsi128_si256(_mm_cvttps_epi32(fl));
}

}  // namespace

THICKET_AVX2 float foliage_noise_avx2(float x, float y, float z, std::uint32_t seed) {
  __m128 t;
  const __m256i i = floor_and_weights(_mm_setr_ps(x, y, z, 0.0f), t);
  // Corners (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1) at z, then at z + 1.
  const __m256 v =
      lattice_values8(_mm256_add_epi32(_mm256_permutevar8x32_epi32(i, _mm256_set1_epi32(0)),
                                       _mm256_setr_epi32(0, 1, 0, 1, 0, 1, 0, 1)),
                      _mm256_add_epi32(_mm256_permutevar8x32_epi32(i, _mm256_set1_epi32(1)),
                                       _mm256_setr_epi32(0, 0, 1, 1, 0, 0, 1, 1)),
                      _mm256_add_epi32(_mm256_permutevar8x32_epi32(i, _mm256_set1_epi32(2)),
                                       _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1)),
                      _mm256_set1_epi32(static_cast<int>(seed)));
  float l[2];
  bilinear2(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1),
            _mm_shuffle_ps(t, t, _MM_SHUFFLE(0, 0, 0, 0)),
            _mm_shuffle_ps(t, t, _MM_SHUFFLE(1, 1, 1, 1)), l);
  const float tz = _mm_cvtss_f32(_mm_shuffle_ps(t, t, _MM_SHUFFLE(2, 2, 2, 2)));
  return l[0] + (l[1] - l[0]) * tz;
}

THICKET_AVX2 float noise2_pair_avx2(float a, float xa, float ya, std::uint32_t seed_a, float b,
                                    float xb, float yb, std::uint32_t seed_b) {
  __m128 t;  // txa tya txb tyb
  const __m256i i = floor_and_weights(_mm_setr_ps(xa, ya, xb, yb), t);
  const __m256i xs =
      _mm256_add_epi32(_mm256_permutevar8x32_epi32(i, _mm256_setr_epi32(0, 0, 0, 0, 2, 2, 2, 2)),
                       _mm256_setr_epi32(0, 1, 0, 1, 0, 1, 0, 1));
  const __m256i ys =
      _mm256_add_epi32(_mm256_permutevar8x32_epi32(i, _mm256_setr_epi32(1, 1, 1, 1, 3, 3, 3, 3)),
                       _mm256_setr_epi32(0, 0, 1, 1, 0, 0, 1, 1));
  const auto sa = static_cast<int>(seed_a), sb = static_cast<int>(seed_b);
  const __m256 v = lattice_values8(xs, ys, _mm256_setzero_si256(),
                                   _mm256_setr_epi32(sa, sa, sa, sa, sb, sb, sb, sb));
  float n[2];
  bilinear2(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1),
            _mm_shuffle_ps(t, t, _MM_SHUFFLE(2, 2, 0, 0)),
            _mm_shuffle_ps(t, t, _MM_SHUFFLE(3, 1, 3, 1)), n);
  return a * n[0] + b * n[1];
}

}  // namespace thicket::render::detail
#endif
