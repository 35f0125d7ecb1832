// Deterministic random numbers: every draw comes from a seeded generator passed in, and
// position-keyed hashes make lazily generated content independent of query order.
#pragma once

#include <cstdint>
#include <random>

namespace thicket::core {

using Rng = std::mt19937_64;

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a fast, well-mixed 64-bit hash.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t v) {
  return mix64(seed ^ (v + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2)));
}

// Hash of a seed and integer coordinates (e.g. a grid cell).
constexpr std::uint64_t hash_cell(std::uint64_t seed, std::int64_t i, std::int64_t j,
                                  std::int64_t k = 0) {
  return hash_combine(hash_combine(hash_combine(seed, static_cast<std::uint64_t>(i)),
                                   static_cast<std::uint64_t>(j)),
                      static_cast<std::uint64_t>(k));
}

// Uniform double in [0, 1) from a hash.
constexpr double hash_to_unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

}  // namespace thicket::core
