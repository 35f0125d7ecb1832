// The pixels of one image row as bits: which of them candidates cover.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace thicket::render::detail {

class RowMask {
 public:
  explicit RowMask(int width) : width_(width), words_(static_cast<std::size_t>(width + 63) / 64) {}
  void clear() { std::fill(words_.begin(), words_.end(), std::uint64_t{0}); }
  void set(int lo, int hi) {  // [lo, hi]
    for (int w = lo >> 6; w <= hi >> 6; ++w) {
      const int a = std::max(lo, w * 64) - w * 64, b = std::min(hi, w * 64 + 63) - w * 64;
      const std::uint64_t ones =
          b - a == 63 ? ~std::uint64_t{0} : ((std::uint64_t{1} << (b - a + 1)) - 1);
      words_[static_cast<std::size_t>(w)] |= ones << a;
    }
  }
  bool test(int u) const { return (words_[static_cast<std::size_t>(u >> 6)] >> (u & 63)) & 1; }
  // The first pixel from u on whose bit is `value`, or the width.
  int next(int u, bool value) const {
    for (int w = u >> 6; w < static_cast<int>(words_.size()); ++w) {
      std::uint64_t bits = words_[static_cast<std::size_t>(w)];
      if (!value) bits = ~bits;
      if (w == u >> 6) bits &= ~std::uint64_t{0} << (u & 63);
      if (bits) return std::min(width_, w * 64 + std::countr_zero(bits));
    }
    return width_;
  }

 private:
  int width_;
  std::vector<std::uint64_t> words_;
};

}  // namespace thicket::render::detail
