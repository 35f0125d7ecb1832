// The flow of a whole downward frame when too few features track: one Lucas-Kanade window as
// large as the frame allows (Lucas and Kanade, IJCAI 1981; OpenCV calcOpticalFlowPyrLK,
// Bouguet 2000), the translation that best aligns the previous frame with the current one.
// It uses every gradient of the frame, however faint, where a small window sees none. How
// well the two frames agree at that translation is their zero-mean normalised correlation.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

namespace thicket::odometry {

struct WholeImageShift {
  cv::Point2f shift_px;  // a pixel of the previous frame is at pixel + shift in the current one
  double correlation = 0;
};

// `prev` and `cur` are 8-bit grey frames of one size; the central part of `prev`, inside a
// border of `margin_px`, is aligned within `cur`, starting from `guess_px`, over `levels`
// pyramid levels with at most `max_iterations` per level. nullopt when the previous frame's
// contrast (grey standard deviation) is below `min_contrast`, when the alignment fails or
// leaves the frame, or when the correlation at the result is below `min_correlation`.
std::optional<WholeImageShift> whole_image_shift(const cv::Mat& prev, const cv::Mat& cur,
                                                 cv::Point2f guess_px, int margin_px, int levels,
                                                 int max_iterations, double min_contrast,
                                                 double min_correlation);

}  // namespace thicket::odometry
