// OpenCV's thread count for a scope (restored on leaving it; 0 makes OpenCV run its parallel
// loops on the calling thread, cv::setNumThreads), and items handed out to OpenCV's threads
// as each is free.
#pragma once

#include <algorithm>
#include <cstddef>
#include <opencv2/core/utility.hpp>

#include "thicket/core/parallel.h"

namespace thicket::core {

class OpenCvThreads {
 public:
  explicit OpenCvThreads(int n) : before_(cv::getNumThreads()) { cv::setNumThreads(n); }
  ~OpenCvThreads() { cv::setNumThreads(before_); }
  OpenCvThreads(const OpenCvThreads&) = delete;
  OpenCvThreads& operator=(const OpenCvThreads&) = delete;

 private:
  int before_;
};

// Runs body(i) for i in [0, n) on OpenCV's threads: as many tasks as OpenCV has threads (at
// most n), each taking the next item when it is done with one, so that items listed
// costliest first are shared out as a greedy schedule would (OpenCV's own split of a range
// gives each thread a fixed block). After the first exception no further item starts; the
// running ones finish and that exception is rethrown here. With one thread, in order here.
template <typename Body>
void opencv_pull(int n, const Body& body) {
  ItemQueue items(static_cast<std::size_t>(std::max(n, 0)));
  const int tasks = std::clamp(cv::getNumThreads(), 1, std::max(n, 1));
  cv::parallel_for_(cv::Range(0, tasks), [&](const cv::Range&) {
    items.work([&](std::size_t i) { body(static_cast<int>(i)); });
  });
  items.rethrow();
}

}  // namespace thicket::core
