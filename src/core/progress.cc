#include "thicket/core/progress.h"

#include <cstdio>

namespace thicket::core {

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  draw(true);
}

Progress::~Progress() {
  if (!enabled_) return;
  draw(true);
  std::fputc('\n', stderr);
}

void Progress::advance(std::size_t n) {
  done_ += n;
  draw(done_ >= total_);
}

void Progress::draw(bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed_s > 0 ? done_ / elapsed_s : 0.0;
  const double share = total_ > 0 ? static_cast<double>(done_) / total_ : 1.0;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(share * kWidth + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '=');
  bar.resize(kWidth, ' ');
  const double eta_s = rate > 0 ? (total_ - done_) / rate : 0.0;
  std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.1f/s  eta %.0f s   ", label_.c_str(), bar.c_str(),
               done_, total_, rate, eta_s);
  std::fflush(stderr);
}

}  // namespace thicket::core
