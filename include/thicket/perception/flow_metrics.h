// The end-point error of a dense optical flow against ground truth (Baker et al., "A Database
// and Evaluation Methodology for Optical Flow", IJCV 2011, sec. 4.1; the measure of MPI Sintel,
// Butler et al., ECCV 2012): the mean over valid pixels of the Euclidean distance between the
// estimated and the true flow vector.
#pragma once

#include <opencv2/core.hpp>

namespace thicket::perception {

struct FlowErrorStats {
  double epe_px = 0;       // mean end-point error over the evaluated pixels
  long long valid_px = 0;  // pixels evaluated
};

// `flow` and `gt` are CV_32FC2 of one size. `invalid` (optional, CV_8UC1 of that size) marks
// pixels to leave out where it is non-zero (Sintel's invalid masks); ground truth that is not
// finite or larger than 1e9 in a component (Middlebury's "unknown") is left out as well.
// Throws core::InputError for wrong types or sizes.
FlowErrorStats end_point_error(const cv::Mat& flow, const cv::Mat& gt,
                               const cv::Mat& invalid = cv::Mat());

}  // namespace thicket::perception
