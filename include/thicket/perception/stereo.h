// Dense stereo disparity by semi-global matching (Hirschmuller, "Stereo Processing by
// Semiglobal Matching and Mutual Information", IEEE TPAMI 30(2), 2008; OpenCV's StereoSGBM,
// which matches Birchfield-Tomasi costs over small blocks instead of mutual information), the
// Middlebury calibration format (Scharstein et al., GCPR 2014), disparity to metric depth, and
// the Middlebury error measures. The paper took its training depth from a stereo camera
// (Dey, Shankar, Zeng et al., sec. "Monocular Depth Prediction"); the dataset generator uses
// compute_disparity on rendered pairs to make such labels, and `thicket stereo` checks it on
// real Middlebury pairs.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "thicket/core/enum_names.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

// OpenCV's SGM variants; names: sgbm, hh, 3way, hh4.
enum class SgmMode { kSgbm, kHh, k3Way, kHh4 };
const core::EnumNames<SgmMode>& enum_names(SgmMode);

// The defaults were chosen on Middlebury Motorcycle and Cones (docs/cli.md, `thicket stereo`):
// 3-way SGM on colour, uniqueness 15 % and the left margin padded give 92.5 % density and
// 5.1 % bad 2 px on Motorcycle, against 84.8 % and 5.7 % of OpenCV's plain SGBM.
// The largest disparity search range, of the configuration and of a calibration's ndisp.
inline constexpr int kMaxDisparities = 1024;

struct StereoOptions {
  // Disparity search range in px (a multiple of 16); 0 takes the calibration's ndisp rounded
  // up to a multiple of 16 (disparity_range), or 64 when there is none.
  int num_disparities = 0;
  int min_disparity_px = 0;  // smallest disparity searched
  int block_size_px = 3;     // side of the matched block (odd)
  // Smoothness penalties of SGM (Hirschmuller 2008, sec. 3.1) per channel and block pixel:
  // OpenCV's P1 and P2 are p1 * channels * block_size_px^2 and p2 * channels * block_size_px^2
  // (the scaling OpenCV's documentation suggests, with 8 and 32).
  double p1 = 8.0;              // penalty of a disparity change of 1 px between neighbours
  double p2 = 32.0;             // penalty of a larger change (p2 > p1)
  int uniqueness_pct = 15;      // best cost must beat the second best by this margin
  int speckle_window_px = 100;  // blobs of at most this many px are removed as speckles (0: off)
  int speckle_range = 2;        // largest disparity step in px inside one blob
  // Left-right check (Hirschmuller 2008, sec. 3.4, as OpenCV does it from the one cost volume):
  // largest difference in px between the left disparity and the right one mapped back.
  // OpenCV always checks; it treats values below 1 as 1.
  int disp12_max_diff = 1;
  int pre_filter_cap = 15;  // clip of the x-derivative prefilter (OpenCV raises lower values to 15)
  // sgbm (5 paths in one pass), hh (8 paths, two passes), 3way (8 paths, faster), hh4 (4 paths).
  SgmMode mode = SgmMode::k3Way;
  bool grey = false;  // match grey images instead of colour
  // A best match at the lower or upper end of the search range is unknown: the true one may
  // lie outside the range (the Middlebury reference counts zero disparity as unknown, too).
  bool reject_range_ends = true;
  // OpenCV leaves the leftmost num_disparities columns empty; padding both images on the left
  // by the search range (edge pixels repeated) gives those columns disparities where their
  // match lies inside the right image.
  bool pad_left = true;
};

void describe(core::ConfigSchema& schema, const std::string& prefix, StereoOptions& opts);

// Disparity of the left image in px (CV_32FC1, x_left - x_right, sub-pixel at 1/16 px), +inf
// where it is unknown (occluded, ambiguous, speckle). `left` and `right` are rectified images
// of the same size, 8-bit grey or BGR. `num_disparities` of 0 in opts means 64. Throws
// core::InputError for empty, mismatched or wrongly typed images and bad options.
cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const StereoOptions& opts);

// The Middlebury calib.txt (key=value lines; cam0=[f 0 cx; 0 f cy; 0 0 1]).
struct MiddleburyCalib {
  double f_px = 0;   // focal length of cam0
  double cx_px = 0;  // principal point of cam0
  double cy_px = 0;
  double doffs_px = 0;    // x difference of the principal points, cx1 - cx0
  double baseline_m = 0;  // camera distance (the file gives mm; a value ending in m is metres)
  int width_px = 0;
  int height_px = 0;
  int ndisp = 0;  // a bound on the disparity range (0: the file has none)
};

// Throws core::InputError naming the file and the line or key that is wrong or missing.
MiddleburyCalib read_middlebury_calib(const std::string& path);

// The search range SGBM uses for a calibration: opts.num_disparities when set, else the
// calibration's ndisp rounded up to a multiple of 16, else 64.
int disparity_range(const StereoOptions& opts, const MiddleburyCalib* calib);

// What a pixel without a match becomes: +inf (as far as can be: sky), or NaN (unknown, as
// depth labels and the stereo depth of the flight loop want it).
enum class NoMatch { kInfinity, kNaN };

// Depth Z = baseline_m * f_px / (d + doffs_px) in metres (CV_32FC1); where the disparity is
// not finite or d + doffs_px <= 0, +inf or NaN as `no_match` says.
cv::Mat disparity_to_depth(const cv::Mat& disparity_px, double f_px, double baseline_m,
                           double doffs_px, NoMatch no_match = NoMatch::kInfinity);

struct StereoMetrics {
  // Among pixels with finite ground truth and a finite estimate: the share (percent) whose
  // absolute error exceeds bad_threshold_px (2 px: Middlebury's "bad 2.0"), and the mean
  // absolute error in px.
  double bad_2_pct = 0;
  double avg_err_px = 0;
  // Share (0..1) of the pixels with finite ground truth that have a finite estimate.
  double density = 0;
  long long gt_px = 0;         // pixels with finite ground truth
  long long evaluated_px = 0;  // of those, with a finite estimate
};

// Both CV_32FC1 of the same size; +inf (any non-finite value) marks an unknown pixel.
StereoMetrics evaluate_disparity(const cv::Mat& disparity_px, const cv::Mat& gt_px,
                                 double bad_threshold_px = 2.0);

}  // namespace thicket::perception
