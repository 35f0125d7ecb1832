// Image files: PFM (float, the Portable Float Map of Middlebury) and PNG via OpenCV.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace thicket::core {

// Writes a CV_32FC1 image as a little-endian greyscale PFM, rows bottom to top.
void write_pfm(const std::string& path, const cv::Mat& image);
// Reads a greyscale PFM (either endianness) as CV_32FC1, top row first.
cv::Mat read_pfm(const std::string& path);
// Writes any image OpenCV can encode; throws InputError when it cannot.
void write_image(const std::string& path, const cv::Mat& image, const std::string& ext = ".png");
// Reads a colour image (BGR); throws InputError naming the file when it cannot.
cv::Mat read_color_image(const std::string& path);

// Colour-maps a depth image (metres, +inf = none) for people: near is warm, far is cold.
cv::Mat colorize_depth(const cv::Mat& depth_m, double max_m);

}  // namespace thicket::core
