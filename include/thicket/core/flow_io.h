// Optical flow files in the Middlebury .flo format (Baker et al., "A Database and Evaluation
// Methodology for Optical Flow", IJCV 2011), as MPI Sintel and TartanAir ship them: the float
// 202021.25 as a tag, int32 width, int32 height, then width * height (u, v) float32 pairs row
// by row from the top, all little-endian.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace thicket::core {

// Reads a .flo file as CV_32FC2 (u, v in px). Throws InputError naming the file for a missing
// file, a wrong tag, a width or height outside 1..100000 (or more than 2^28 pixels), a short
// (truncated) file or trailing bytes.
cv::Mat read_flo(const std::string& path);
// Writes a CV_32FC2 flow as a .flo file; throws InputError when it cannot.
void write_flo(const std::string& path, const cv::Mat& flow);

}  // namespace thicket::core
