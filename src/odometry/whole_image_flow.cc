#include "thicket/odometry/whole_image_flow.h"

#include <cmath>
#include <opencv2/video/tracking.hpp>

namespace thicket::odometry {

std::optional<WholeImageShift> whole_image_shift(const cv::Mat& prev, const cv::Mat& cur,
                                                 cv::Point2f guess_px, int margin_px,
                                                 int max_iterations, double min_contrast,
                                                 double min_correlation) {
  CV_Assert(prev.type() == CV_8UC1 && cur.type() == CV_8UC1 && prev.size() == cur.size());
  const cv::Rect inner(margin_px, margin_px, prev.cols - 2 * margin_px, prev.rows - 2 * margin_px);
  if (inner.width < 16 || inner.height < 16) return std::nullopt;
  const cv::Mat templ = prev(inner);
  cv::Scalar mean, stddev;
  cv::meanStdDev(templ, mean, stddev);
  if (!(stddev[0] >= min_contrast)) return std::nullopt;
  // The warp takes template pixels into `cur`: the template's offset plus the flow.
  cv::Mat warp = (cv::Mat_<float>(2, 3) << 1, 0, static_cast<float>(margin_px + guess_px.x), 0, 1,
                  static_cast<float>(margin_px + guess_px.y));
  double rho = 0;
  try {
    rho = cv::findTransformECC(
        templ, cur, warp, cv::MOTION_TRANSLATION,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, max_iterations, 1e-9),
        cv::noArray(), 5);
  } catch (const cv::Exception&) {
    return std::nullopt;  // the correlation became undefined (a flat or vanished overlap)
  }
  const cv::Point2f shift(warp.at<float>(0, 2) - static_cast<float>(margin_px),
                          warp.at<float>(1, 2) - static_cast<float>(margin_px));
  if (!std::isfinite(rho) || rho < min_correlation || !std::isfinite(shift.x) ||
      !std::isfinite(shift.y) || std::abs(shift.x) > static_cast<float>(margin_px) ||
      std::abs(shift.y) > static_cast<float>(margin_px)) {
    return std::nullopt;
  }
  return WholeImageShift{shift, rho};
}

}  // namespace thicket::odometry
