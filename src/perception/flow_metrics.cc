#include "thicket/perception/flow_metrics.h"

#include <cmath>
#include <string>

#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

}  // namespace

FlowErrorStats end_point_error(const cv::Mat& flow, const cv::Mat& gt, const cv::Mat& invalid) {
  if (flow.type() != CV_32FC2 || gt.type() != CV_32FC2) {
    throw core::InputError("flow eval: flow and ground truth must be two-channel float images");
  }
  if (flow.size() != gt.size()) {
    throw core::InputError("flow eval: flow is " + size_text(flow) + " but the ground truth is " +
                           size_text(gt));
  }
  if (!invalid.empty() && (invalid.type() != CV_8UC1 || invalid.size() != gt.size())) {
    throw core::InputError("flow eval: the invalid mask is " + size_text(invalid) +
                           " (8-bit grey expected) but the ground truth is " + size_text(gt));
  }
  FlowErrorStats s;
  double sum = 0;
  for (int y = 0; y < gt.rows; ++y) {
    const cv::Vec2f* f = flow.ptr<cv::Vec2f>(y);
    const cv::Vec2f* g = gt.ptr<cv::Vec2f>(y);
    const uchar* bad = invalid.empty() ? nullptr : invalid.ptr<uchar>(y);
    for (int x = 0; x < gt.cols; ++x) {
      if (bad && bad[x] != 0) continue;
      const float gu = g[x][0], gv = g[x][1];
      if (!std::isfinite(gu) || !std::isfinite(gv) || std::abs(gu) > 1e9f || std::abs(gv) > 1e9f) {
        continue;
      }
      sum += std::hypot(static_cast<double>(f[x][0]) - gu, static_cast<double>(f[x][1]) - gv);
      ++s.valid_px;
    }
  }
  if (s.valid_px > 0) s.epe_px = sum / static_cast<double>(s.valid_px);
  return s;
}

}  // namespace thicket::perception
