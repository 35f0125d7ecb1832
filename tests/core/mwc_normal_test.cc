#include "thicket/core/mwc_normal.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <vector>

namespace thicket::core {
namespace {

// The floats of cv::RNG(state).fill(NORMAL, 0, 1) on a continuous CV_32FC(channels) matrix.
std::vector<float> opencv_normals(std::uint64_t state, int rows, int cols, int channels) {
  cv::Mat m(rows, cols, CV_32FC(channels));
  cv::RNG rng(state);
  rng.fill(m, cv::RNG::NORMAL, 0.0, 1.0);
  return {m.ptr<float>(), m.ptr<float>() + m.total() * channels};
}

std::vector<float> ours(std::uint64_t state, std::size_t n) {
  std::vector<float> v(n);
  fill_normal_as_cv_rng(state, v.data(), n);
  return v;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(MwcNormal, TheCameraNoiseOfManySeedsIsOpenCvsToTheBit) {
  // 320x240x3 floats per seed: more than fifty buffers of draws each, every strip, the tail.
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    const std::uint64_t state = seed * 0x9e3779b97f4a7c15ULL | 1;
    EXPECT_TRUE(same_bits(opencv_normals(state, 240, 320, 3), ours(state, 240 * 320 * 3)))
        << "state " << state;
  }
}

TEST(MwcNormal, ShortAndOddLengthsAndOneChannel) {
  for (const int n : {1, 2, 7, 8, 9, 4095, 4096, 4097, 12289}) {
    EXPECT_TRUE(same_bits(opencv_normals(12345, 1, n, 1), ours(12345, n))) << n;
  }
}

TEST(MwcNormal, SeedsAtOrAboveTheModulusAndZero) {
  // States at or above a * 2^32 - 1 are not yet congruential ones: the first steps go one at a
  // time. cv::RNG(0) starts from 0xffffffff.
  for (const std::uint64_t state : {~0ULL, 0xf83f6309ffffffffULL, 0xf83f630a00000000ULL,
                                    0xf83f6309fffffffeULL, 0ULL, 1ULL, 0xffffffffULL}) {
    EXPECT_TRUE(same_bits(opencv_normals(state, 100, 100, 3), ours(state, 30000)))
        << "state " << state;
  }
}

TEST(MwcNormal, EveryStripAtItsFastBoundIsDecidedAsOpenCvDecides) {
  // The first draw is the state's low word, hz. For every strip and sign, the bound between
  // the fast path (one draw) and the others is found by bisection on OpenCV's own generator;
  // around it, and on a grid, the first three samples must agree: a bound of ours off by one
  // would take another number of draws and shift the samples after.
  constexpr std::uint64_t kHigh = 0x12345678ULL << 32;
  auto state_of = [](std::uint32_t strip, std::uint32_t k, bool negative) {
    const std::uint32_t magnitude = strip + 128U * k;
    return kHigh | (negative ? 0U - magnitude : magnitude);
  };
  auto fast_in_cv = [](std::uint64_t state) {
    cv::RNG rng(state);
    rng.gaussian(1.0);
    return rng.state ==
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(state)) * 4164903690ULL +
               (state >> 32);
  };
  auto agree = [](std::uint64_t state) {
    return same_bits(opencv_normals(state, 1, 3, 1), ours(state, 3));
  };
  int refused_strips = 0;
  for (std::uint32_t strip = 0; strip < 128; ++strip) {
    for (const bool negative : {false, true}) {
      std::uint32_t lo = 0, hi = 1U << 24;  // k: magnitude strip + 128 k below 2^31
      if (!fast_in_cv(state_of(strip, lo, negative))) {
        hi = 0;
      } else {
        while (hi - lo > 1) {
          const std::uint32_t mid = lo + (hi - lo) / 2;
          (fast_in_cv(state_of(strip, mid, negative)) ? lo : hi) = mid;
        }
      }
      refused_strips += hi < (1U << 24);
      for (const std::uint32_t k : {hi - 2, hi - 1, hi, hi + 1}) {
        if (k >= (1U << 24)) continue;
        ASSERT_TRUE(agree(state_of(strip, k, negative)))
            << "strip " << strip << " k " << k << (negative ? " negative" : "");
      }
      for (std::uint32_t k = 0; k < (1U << 24); k += 0x7fffdU) {
        ASSERT_TRUE(agree(state_of(strip, k, negative))) << "strip " << strip << " k " << k;
      }
    }
  }
  EXPECT_GE(refused_strips, 2 * 127);  // strip 1's bound is 0: every draw of it is refused
}

}  // namespace
}  // namespace thicket::core
