// The AVX2 forms of camera_rows.h: eight floats (four doubles for vignetting; eight pixels,
// two at a time, for the blur's views) at a time, compiled for AVX2 per function and called
// only where the CPU has it. The tails of the rows, and the blur's pixels with a tap beyond
// the left or right edge, go through the scalar forms.
#include "camera_rows.h"

#if THICKET_CAMERA_ROWS_AVX2
#include <immintrin.h>

#include <cstring>

#define THICKET_AVX2 __attribute__((target("avx2")))

namespace thicket::render::detail {

bool camera_rows_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

namespace {

// r[0] x s + r[1] y s + r[2] s + t c, left to right as the scalar form.
THICKET_AVX2 inline __m256 rotated(const __m256* r, __m256 x, __m256 y, __m256 s, __m256 t,
                                   __m256 c) {
  const __m256 a = _mm256_mul_ps(_mm256_mul_ps(r[0], x), s);
  const __m256 b = _mm256_mul_ps(_mm256_mul_ps(r[1], y), s);
  return _mm256_add_ps(_mm256_add_ps(_mm256_add_ps(a, b), _mm256_mul_ps(r[2], s)),
                       _mm256_mul_ps(t, c));
}

}  // namespace

THICKET_AVX2 void image_motion_row_avx2(const MotionRow& m, const float* z, int cols, float y,
                                        float* du, float* dv) {
  const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 half = _mm256_set1_ps(0.5f), cx = _mm256_set1_ps(m.cx), fx = _mm256_set1_ps(m.fx);
  const __m256 fy = _mm256_set1_ps(m.fy), vy = _mm256_set1_ps(y);
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
  const __m256 inf = _mm256_set1_ps(INFINITY), eps = _mm256_set1_ps(1e-6f);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  __m256 R[9], c[3];
  for (int k = 0; k < 9; ++k) R[k] = _mm256_set1_ps(m.R[k]);
  for (int k = 0; k < 3; ++k) c[k] = _mm256_set1_ps(m.c[k]);
  int u = 0;
  for (; u + 8 <= cols; u += 8) {
    const __m256 fu = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(u)), lanes);
    const __m256 x = _mm256_div_ps(_mm256_sub_ps(_mm256_add_ps(fu, half), cx), fx);
    const __m256 zu = _mm256_loadu_ps(z + u);
    const __m256 finite = _mm256_cmp_ps(_mm256_and_ps(zu, abs_mask), inf, _CMP_LT_OQ);
    const __m256 s = _mm256_blendv_ps(one, zu, finite);
    const __m256 t = _mm256_blendv_ps(zero, one, finite);
    const __m256 px = rotated(R, x, vy, s, t, c[0]);
    const __m256 py = rotated(R + 3, x, vy, s, t, c[1]);
    const __m256 pz = _mm256_max_ps(eps, rotated(R + 6, x, vy, s, t, c[2]));  // NaN kept
    _mm256_storeu_ps(du + u, _mm256_mul_ps(fx, _mm256_sub_ps(_mm256_div_ps(px, pz), x)));
    _mm256_storeu_ps(dv + u, _mm256_mul_ps(fy, _mm256_sub_ps(_mm256_div_ps(py, pz), vy)));
  }
  image_motion_row_scalar(m, z, cols, y, du, dv, u);
}

namespace {

// i clamped to [0, last].
THICKET_AVX2 inline __m256i clamp(__m256i i, __m256i last) {
  return _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), last);
}

// One pixel's taps times its weights: [B top, B bottom, G top, G bottom | R top, R bottom,
// 0, 0] as int32, from the 8 bytes at each tap row (the left tap's BGR, then the right one's)
// and the pixel's two weight pairs (top, bottom).
THICKET_AVX2 inline __m256i taps(const std::uint8_t* top, const std::uint8_t* bottom,
                                 const std::int32_t* weights) {
  // int16 pairs (left, right) of B, G / R from [B0 G0 R0 B1 G1 R1 . .] (top, bytes 0 to 7)
  // and the same of the bottom row (bytes 8 to 15).
  const __m256i pairs =
      _mm256_setr_epi8(0, -1, 3, -1, 8, -1, 11, -1, 1, -1, 4, -1, 9, -1, 12, -1, 2, -1, 5, -1, 10,
                       -1, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  std::int64_t t, b, w;
  std::memcpy(&w, weights, 8);
  std::memcpy(&t, top, 8);
  std::memcpy(&b, bottom, 8);
  const __m128i both = _mm_set_epi64x(b, t);
  const __m256i p = _mm256_shuffle_epi8(_mm256_broadcastsi128_si256(both), pairs);
  return _mm256_madd_epi16(p, _mm256_set1_epi64x(w));
}

}  // namespace

THICKET_AVX2 void blur_row_avx2(const BlurImage& img, const float* du, const float* dv, int v,
                                int samples, float* out) {
  const std::int32_t* weights = remap_weight_pairs();
  const __m256i half = _mm256_set1_epi32(1 << 14);
  const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 fv = _mm256_set1_ps(static_cast<float>(v)), k32 = _mm256_set1_ps(32.0f);
  const __m256i one = _mm256_set1_epi32(1), m31 = _mm256_set1_epi32(31);
  const __m256i last_v = _mm256_set1_epi32(img.height - 1);
  // Left taps in [0, width - 2] have their right tap beside them, unclamped.
  const __m256i inner_u = _mm256_set1_epi32(img.width - 2);
  const __m256i step = _mm256_set1_epi32(static_cast<int>(img.step));
  const __m256 scale = _mm256_set1_ps(static_cast<float>(1.0 / samples));
  const __m256i bgr_of_two = _mm256_setr_epi32(0, 1, 4, 2, 3, 6, 7, 7);
  const __m256i six = _mm256_setr_epi32(-1, -1, -1, -1, -1, -1, 0, 0);
  constexpr int kMaxSamples = 16;
  alignas(32) std::int32_t top[kMaxSamples][8], bottom[kMaxSamples][8], frac[kMaxSamples][8];
  int u = 0;
  for (; u + 8 <= img.width && samples <= kMaxSamples; u += 8) {
    const __m256 fu = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(u)), lanes);
    const __m256 pu = _mm256_loadu_ps(du + u), pv = _mm256_loadu_ps(dv + u);
    __m256i outside = _mm256_setzero_si256();
    for (int j = 0; j < samples; ++j) {
      const __m256 f = _mm256_set1_ps((static_cast<float>(j) + 0.5f) / static_cast<float>(samples));
      const __m256 mx = _mm256_add_ps(fu, _mm256_mul_ps(f, pu));
      const __m256 my = _mm256_add_ps(fv, _mm256_mul_ps(f, pv));
      const __m256i X = _mm256_cvtps_epi32(_mm256_mul_ps(mx, k32));
      const __m256i Y = _mm256_cvtps_epi32(_mm256_mul_ps(my, k32));
      const __m256i ix = _mm256_srai_epi32(X, 5), iy = _mm256_srai_epi32(Y, 5);
      outside =
          _mm256_or_si256(outside, _mm256_or_si256(_mm256_cmpgt_epi32(ix, inner_u),
                                                   _mm256_cmpgt_epi32(_mm256_setzero_si256(), ix)));
      const __m256i c = _mm256_add_epi32(ix, _mm256_add_epi32(ix, ix));
      const __m256i r0 = _mm256_mullo_epi32(clamp(iy, last_v), step);
      const __m256i r1 = _mm256_mullo_epi32(clamp(_mm256_add_epi32(iy, one), last_v), step);
      _mm256_store_si256(reinterpret_cast<__m256i*>(top[j]), _mm256_add_epi32(r0, c));
      _mm256_store_si256(reinterpret_cast<__m256i*>(bottom[j]), _mm256_add_epi32(r1, c));
      _mm256_store_si256(reinterpret_cast<__m256i*>(frac[j]),
                         _mm256_add_epi32(_mm256_slli_epi32(_mm256_and_si256(Y, m31), 5),
                                          _mm256_and_si256(X, m31)));
    }
    if (!_mm256_testz_si256(outside, outside)) {  // a tap beyond the left or right edge
      blur_row_scalar(img, du, dv, v, samples, out, u, u + 8);
      continue;
    }
    float* o = out + 3 * u;
    for (int k = 0; k < 8; k += 2) {
      __m256i sum = _mm256_setzero_si256();
      for (int j = 0; j < samples; ++j) {
        // [B G] of pixels k, k + 1 in the low lane, [R 0] of both in the high one.
        const __m256i two = _mm256_hadd_epi32(
            taps(img.data + top[j][k], img.data + bottom[j][k], weights + 2 * frac[j][k]),
            taps(img.data + top[j][k + 1], img.data + bottom[j][k + 1],
                 weights + 2 * frac[j][k + 1]));
        sum = _mm256_add_epi32(sum, _mm256_srai_epi32(_mm256_add_epi32(two, half), 15));
      }
      // [B0 G0 B1 G1 R0 0 R1 0] to [B0 G0 R0 B1 G1 R1 . .].
      const __m256 value = _mm256_mul_ps(_mm256_cvtepi32_ps(sum), scale);
      _mm256_maskstore_ps(o + 3 * k, six, _mm256_permutevar8x32_ps(value, bgr_of_two));
    }
  }
  blur_row_scalar(img, du, dv, v, samples, out, u);
}

THICKET_AVX2 void vignette_row_avx2(const double* one_plus_x2, double y2, double scale, int cols,
                                    float* p) {
  const __m256d one = _mm256_set1_pd(1.0), vy2 = _mm256_set1_pd(y2), vs = _mm256_set1_pd(scale);
  int u = 0;
  alignas(16) float f[4];
  for (; u + 4 <= cols; u += 4) {
    const __m256d c2 = _mm256_div_pd(one, _mm256_add_pd(_mm256_loadu_pd(one_plus_x2 + u), vy2));
    const __m256d keep =
        _mm256_sub_pd(one, _mm256_mul_pd(vs, _mm256_sub_pd(one, _mm256_mul_pd(c2, c2))));
    _mm_store_ps(f, _mm256_cvtpd_ps(keep));
    for (int k = 0; k < 4; ++k) {
      float* q = p + 3 * (u + k);
      q[0] *= f[k];
      q[1] *= f[k];
      q[2] *= f[k];
    }
  }
  vignette_row_scalar(one_plus_x2, y2, scale, cols, p, u);
}

THICKET_AVX2 void expose_row_avx2(const float* light, const float* noise, int n, float gain,
                                  float shot, float read2, std::uint8_t* out) {
  const __m256 g = _mm256_set1_ps(gain), vshot = _mm256_set1_ps(shot),
               vread2 = _mm256_set1_ps(read2);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 s = _mm256_mul_ps(g, _mm256_loadu_ps(light + i));
    const __m256 root = _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(vshot, s), vread2));
    const __m256 value = _mm256_add_ps(s, _mm256_mul_ps(_mm256_loadu_ps(noise + i), root));
    // cvRound (to nearest even; out of range: INT_MIN), then saturation to 0..255.
    const __m256i rounded = _mm256_cvtps_epi32(value);
    const __m128i words =
        _mm_packs_epi32(_mm256_castsi256_si128(rounded), _mm256_extractf128_si256(rounded, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + i), _mm_packus_epi16(words, words));
  }
  expose_row_scalar(light, noise, n, gain, shot, read2, out, i);
}

}  // namespace thicket::render::detail

#endif
