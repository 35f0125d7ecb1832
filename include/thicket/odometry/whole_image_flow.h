// The flow of a whole downward frame when too few features track: the translation that
// aligns the previous frame with the current one by enhanced correlation (Evangelidis and
// Psarakis, "Parametric image alignment using enhanced correlation coefficient maximization",
// IEEE TPAMI 2008; OpenCV findTransformECC), which uses every gradient of the image, however
// faint, and reports how well the two frames agree (a zero-mean normalised correlation).
#pragma once

#include <opencv2/core.hpp>
#include <optional>

namespace thicket::odometry {

struct WholeImageShift {
  cv::Point2f shift_px;  // a pixel of the previous frame is at pixel + shift in the current one
  double correlation = 0;
};

// `prev` and `cur` are 8-bit grey frames of one size; the central part of `prev`, inside a
// border of `margin_px`, is aligned within `cur`, starting from `guess_px`. nullopt when the
// previous frame's contrast (grey standard deviation) is below `min_contrast`, when the
// alignment fails or leaves the frame, or when its correlation is below `min_correlation`.
std::optional<WholeImageShift> whole_image_shift(const cv::Mat& prev, const cv::Mat& cur,
                                                 cv::Point2f guess_px, int margin_px,
                                                 int max_iterations, double min_contrast,
                                                 double min_correlation);

}  // namespace thicket::odometry
