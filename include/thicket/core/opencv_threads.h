// OpenCV's thread count for a scope (restored on leaving it). 0 makes OpenCV run its
// parallel loops on the calling thread (cv::setNumThreads).
#pragma once

#include <opencv2/core/utility.hpp>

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

}  // namespace thicket::core
