// A progress line for long jobs on stderr: "label  [=====     ] 120/400  12.3/s  eta 23 s".
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace thicket::core {

class Progress {
 public:
  // Draws nothing when `enabled` is false (--quiet).
  Progress(std::string label, std::size_t total, bool enabled);
  ~Progress();  // ends the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Marks `n` more units done; redraws at most ten times a second.
  void advance(std::size_t n = 1);
  std::size_t done() const { return done_; }

 private:
  void draw(bool force);

  std::string label_;
  std::size_t total_, done_ = 0;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace thicket::core
