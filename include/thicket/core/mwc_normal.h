// Standard normal samples exactly as OpenCV 4.6's cv::RNG draws them, faster. The generator is the
// same multiply-with-carry one (Marsaglia 2003, "Random number generators", J. Mod. Appl. Stat.
// Methods 2(1)) and the same ziggurat of 128 strips (Marsaglia and Tsang 2000, "The ziggurat method
// for generating random variables", J. Stat. Softw. 5(8)), so the floats are the same bit for bit.
// What differs: a multiply-with-carry generator is a multiplicative congruential one modulo a *
// 2^32 - 1 (a its multiplier), so it can jump ahead, and its uniform draws are computed in eight
// independent lanes instead of one chain of dependent multiplications. What is left is the
// ziggurat's own work: one sample in 36 is refused by the fast test and takes an exponential or
// logarithm.
#pragma once

#include <cstddef>
#include <cstdint>

namespace thicket::core {

// Writes out[0, n) as cv::RNG(state).fill(m, cv::RNG::NORMAL, 0.0, 1.0) writes the n floats
// of a continuous CV_32F matrix m of any channel count (cv::RNG(0) starts from 0xffffffff,
// as here).
void fill_normal_as_cv_rng(std::uint64_t state, float* out, std::size_t n);

}  // namespace thicket::core
