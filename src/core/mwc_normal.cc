#include "thicket/core/mwc_normal.h"

#include <array>
#include <cfloat>
#include <cmath>
#include <memory>

namespace thicket::core {
namespace {

// The multiply-with-carry step s -> a * (s mod 2^32) + s / 2^32 (OpenCV's RNG_NEXT).
constexpr std::uint64_t kA = 4164903690U;
// It is multiplication by a modulo m = a * 2^32 - 1: a * 2^32 = 1 (mod m), so a * s = a * lo +
// hi (mod m); states below m stay below m.
constexpr std::uint64_t kM = (kA << 32) - 1;
constexpr int kLanes = 8;
constexpr int kLaneDraws = 512;
constexpr int kChunk = kLanes * kLaneDraws;

inline std::uint64_t step(std::uint64_t s) {
  return static_cast<std::uint64_t>(static_cast<std::uint32_t>(s)) * kA + (s >> 32);
}

__extension__ using Wide = unsigned __int128;

inline std::uint64_t mul_mod(std::uint64_t x, std::uint64_t y) {
  return static_cast<std::uint64_t>(static_cast<Wide>(x) * y % kM);
}

// a^(j * kLaneDraws) mod m: where lane j starts in a chunk.
std::array<std::uint64_t, kLanes> lane_jumps() {
  std::uint64_t per_lane = 1, base = kA;
  for (int e = kLaneDraws; e > 0; e >>= 1, base = mul_mod(base, base)) {
    if (e & 1) per_lane = mul_mod(per_lane, base);
  }
  std::array<std::uint64_t, kLanes> jumps{};
  jumps[0] = 1;
  for (int j = 1; j < kLanes; ++j) jumps[j] = mul_mod(jumps[j - 1], per_lane);
  return jumps;
}

// The uniform 32-bit draws of one generator in order: the low word of each state, then the
// step. A chunk's lanes start where the serial chain would be, by jumping ahead.
class Draws {
 public:
  explicit Draws(std::uint64_t state) : s_(state) {}
  // Refills the buffer with the next draws; returns how many.
  int refill() {
    static const std::array<std::uint64_t, kLanes> jumps = lane_jumps();
    if (s_ >= kM) {  // a seed above m: one step at a time until it is below (m stays m)
      buf_[0] = static_cast<std::uint32_t>(s_);
      s_ = step(s_);
      return 1;
    }
    std::uint64_t lane[kLanes];
#pragma GCC unroll 8
    for (int j = 0; j < kLanes; ++j) lane[j] = mul_mod(s_, jumps[j]);
    for (int t = 0; t < kLaneDraws; ++t) {
#pragma GCC unroll 8
      for (int j = 0; j < kLanes; ++j) {
        buf_[j * kLaneDraws + t] = static_cast<std::uint32_t>(lane[j]);
        lane[j] = step(lane[j]);
      }
    }
    s_ = lane[kLanes - 1];
    return kChunk;
  }
  const std::uint32_t* data() const { return buf_; }

 private:
  std::uint64_t s_;  // the state of the draw after the buffer's last
  std::uint32_t buf_[kChunk];
};

// The ziggurat's tables as Marsaglia and Tsang set them up for 128 strips (and OpenCV after
// them): kn the fast acceptance bounds, wn the strip widths over 2^31, fn the density at the
// strips' edges.
struct Ziggurat {
  std::uint32_t kn[128];
  float wn[128], fn[128];
};

Ziggurat make_ziggurat() {
  Ziggurat z{};
  const double m1 = 2147483648.0, vn = 9.91256303526217e-3;
  double dn = 3.442619855899, tn = dn;
  const double q = vn / std::exp(-.5 * dn * dn);
  z.kn[0] = static_cast<std::uint32_t>((dn / q) * m1);
  z.kn[1] = 0;
  z.wn[0] = static_cast<float>(q / m1);
  z.wn[127] = static_cast<float>(dn / m1);
  z.fn[0] = 1.f;
  z.fn[127] = static_cast<float>(std::exp(-.5 * dn * dn));
  for (int i = 126; i >= 1; --i) {
    dn = std::sqrt(-2. * std::log(vn / dn + std::exp(-.5 * dn * dn)));
    z.kn[i + 1] = static_cast<std::uint32_t>((dn / tn) * m1);
    tn = dn;
    z.fn[i] = static_cast<float>(std::exp(-.5 * dn * dn));
    z.wn[i] = static_cast<float>(dn / m1);
  }
  return z;
}

// Where the next draw is: a cursor over the buffer of the draws.
struct Cursor {
  Draws* draws;
  const std::uint32_t *at, *end;
  [[gnu::always_inline]] std::uint32_t next() {
    if (at == end) [[unlikely]]
      refill();
    return *at++;
  }
  [[gnu::noinline]] void refill() {
    at = draws->data();
    end = at + draws->refill();
  }
};

constexpr float kUnit = 2.3283064365386962890625e-10f;  // 2^-32

// The ziggurat's fast test of a draw hz: below its strip's bound, the sample is hz times the
// strip's width, and the draw is the sample's only one.
inline bool fast(const Ziggurat& z, std::int32_t hz, float& x) {
  const int iz = hz & 127;
  x = static_cast<float>(hz) * z.wn[iz];
  const std::uint32_t magnitude =
      hz < 0 ? 0U - static_cast<std::uint32_t>(hz) : static_cast<std::uint32_t>(hz);
  return magnitude < z.kn[iz];
}

// The ziggurat's other cases, for a draw hz that the fast test refused: the tail beyond the
// base strip, or a wedge of another strip; a wedge refused starts over with the next draw.
[[gnu::noinline]] float rare_normal(const Ziggurat& z, std::int32_t hz, Cursor& c) {
  constexpr float kTail = 3.442620f;  // where the right tail starts
  for (;;) {
    const int iz = hz & 127;
    if (iz == 0) {  // the base strip: the tail beyond kTail
      float x, y;
      do {
        x = static_cast<float>(c.next()) * kUnit;
        y = static_cast<float>(c.next()) * kUnit;
        x = static_cast<float>(-std::log(x + FLT_MIN) * 0.2904764);  // 1 / kTail
        y = static_cast<float>(-std::log(y + FLT_MIN));
      } while (y + y < x * x);
      return hz > 0 ? kTail + x : -kTail - x;
    }
    const float x = static_cast<float>(hz) * z.wn[iz];
    const float y = static_cast<float>(c.next()) * kUnit;
    if (z.fn[iz] + y * (z.fn[iz - 1] - z.fn[iz]) < std::exp(-.5 * x * x)) return x;
    hz = static_cast<std::int32_t>(c.next());
    float fast_x;
    if (fast(z, hz, fast_x)) return fast_x;
  }
}

inline float normal(const Ziggurat& z, Cursor& c) {
  const auto hz = static_cast<std::int32_t>(c.next());
  float x;
  return fast(z, hz, x) ? x : rare_normal(z, hz, c);
}

}  // namespace

void fill_normal_as_cv_rng(std::uint64_t state, float* out, std::size_t n) {
  static const Ziggurat z = make_ziggurat();
  auto draws = std::make_unique<Draws>(state != 0 ? state : 0xffffffffU);
  Cursor c{draws.get(), draws->data(), draws->data()};
  for (std::size_t i = 0; i < n; ++i) out[i] = normal(z, c);
}

}  // namespace thicket::core
