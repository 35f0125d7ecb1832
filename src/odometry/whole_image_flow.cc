#include "thicket/odometry/whole_image_flow.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <vector>

namespace thicket::odometry {

std::optional<WholeImageShift> whole_image_shift(const cv::Mat& prev, const cv::Mat& cur,
                                                 cv::Point2f guess_px, int margin_px, int levels,
                                                 int max_iterations, double min_contrast,
                                                 double min_correlation) {
  CV_Assert(prev.type() == CV_8UC1 && cur.type() == CV_8UC1 && prev.size() == cur.size());
  // The largest odd window inside the border, centred on the frame.
  const int w = (prev.cols - 2 * margin_px - 1) | 1, h = (prev.rows - 2 * margin_px - 1) | 1;
  if (w < 15 || h < 15) return std::nullopt;
  const cv::Point2f centre(0.5f * static_cast<float>(prev.cols - 1),
                           0.5f * static_cast<float>(prev.rows - 1));
  const cv::Mat templ = prev(cv::Rect((prev.cols - w) / 2, (prev.rows - h) / 2, w, h));
  cv::Scalar mean, stddev;
  cv::meanStdDev(templ, mean, stddev);
  if (!(stddev[0] >= min_contrast)) return std::nullopt;

  std::vector<cv::Point2f> from{centre}, to{centre + guess_px};
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(
      prev, cur, from, to, status, err, cv::Size(w, h), levels,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, max_iterations, 0.001),
      cv::OPTFLOW_USE_INITIAL_FLOW, 1e-7);
  const cv::Point2f shift = to[0] - centre;
  if (!status[0] || !std::isfinite(shift.x) || !std::isfinite(shift.y) ||
      std::abs(shift.x) > static_cast<float>(margin_px) ||
      std::abs(shift.y) > static_cast<float>(margin_px)) {
    return std::nullopt;
  }
  // Agreement at the result: the template against the current frame sampled there.
  cv::Mat seen, t, score;
  cv::getRectSubPix(cur, templ.size(), centre + shift, seen, CV_32F);
  templ.convertTo(t, CV_32F);
  cv::matchTemplate(seen, t, score, cv::TM_CCOEFF_NORMED);
  const double rho = score.at<float>(0, 0);
  if (!std::isfinite(rho) || rho < min_correlation) return std::nullopt;
  return WholeImageShift{shift, rho};
}

}  // namespace thicket::odometry
