// Value noise on an integer lattice with smoothstep interpolation (Perlin, "An image
// synthesizer", SIGGRAPH 1985, in its value-noise form), for textures fixed in world coordinates.
#pragma once

#include <cmath>
#include <cstdint>

namespace thicket::render {

inline std::uint32_t lattice_hash(std::int32_t x, std::int32_t y, std::int32_t z,
                                  std::uint32_t seed) {
  std::uint32_t h = seed ^ (static_cast<std::uint32_t>(x) * 0x8da6b343u) ^
                    (static_cast<std::uint32_t>(y) * 0xd8163841u) ^
                    (static_cast<std::uint32_t>(z) * 0xcb1ab31fu);
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return h;
}

inline float lattice_value(std::int32_t x, std::int32_t y, std::int32_t z, std::uint32_t seed) {
  return static_cast<float>(lattice_hash(x, y, z, seed) >> 8) * (1.0f / 16777216.0f);
}

inline float smooth(float t) { return t * t * (3.0f - 2.0f * t); }

// floor() for |x| < 2^31, without a library call.
inline std::int32_t floor_to_int(float x) {
  const auto i = static_cast<std::int32_t>(x);
  return i - (x < static_cast<float>(i));
}

// 2-D value noise in [0, 1]; `period` > 0 wraps the lattice (a tileable texture).
inline float value_noise2(float x, float y, std::uint32_t seed, std::int32_t period = 0) {
  std::int32_t ix = floor_to_int(x), iy = floor_to_int(y);
  const auto fx = static_cast<float>(ix), fy = static_cast<float>(iy);
  const float tx = smooth(x - fx), ty = smooth(y - fy);
  std::int32_t ix1 = ix + 1, iy1 = iy + 1;
  if (period > 0) {
    ix = ((ix % period) + period) % period, iy = ((iy % period) + period) % period;
    ix1 = (ix + 1) % period, iy1 = (iy + 1) % period;
  }
  const float a = lattice_value(ix, iy, 0, seed), b = lattice_value(ix1, iy, 0, seed);
  const float c = lattice_value(ix, iy1, 0, seed), d = lattice_value(ix1, iy1, 0, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// 3-D value noise in [0, 1].
inline float value_noise3(float x, float y, float z, std::uint32_t seed) {
  const std::int32_t ix = floor_to_int(x), iy = floor_to_int(y), iz = floor_to_int(z);
  const auto fx = static_cast<float>(ix), fy = static_cast<float>(iy), fz = static_cast<float>(iz);
  const float tx = smooth(x - fx), ty = smooth(y - fy), tz = smooth(z - fz);
  auto layer = [&](std::int32_t k) {
    const float a = lattice_value(ix, iy, k, seed), b = lattice_value(ix + 1, iy, k, seed);
    const float c = lattice_value(ix, iy + 1, k, seed), d = lattice_value(ix + 1, iy + 1, k, seed);
    const float ab = a + (b - a) * tx, cd = c + (d - c) * tx;
    return ab + (cd - ab) * ty;
  };
  const float l0 = layer(iz), l1 = layer(iz + 1);
  return l0 + (l1 - l0) * tz;
}

}  // namespace thicket::render
