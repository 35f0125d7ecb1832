// Image files: PFM (float, the Portable Float Map of Middlebury), PNG (libpng) and JPEG
// (libjpeg), read as OpenCV's imread reads them, and TIFF (libtiff: aerial tiles).
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace thicket::core {

// Writes a CV_32FC1 image as a little-endian greyscale PFM, rows bottom to top.
void write_pfm(const std::string& path, const cv::Mat& image);
// Reads a greyscale PFM (either endianness) as CV_32FC1, top row first.
cv::Mat read_pfm(const std::string& path);
// Writes an 8- or 16-bit image of 1 (grey), 3 (BGR) or 4 (BGRA) channels as PNG, durably
// (write_file); `ext` must be ".png". Throws InputError naming the file when it cannot.
void write_image(const std::string& path, const cv::Mat& image, const std::string& ext = ".png");

enum class ImageMode {
  kColor,     // CV_8UC3 BGR: grey expanded, alpha dropped, 16 bits cut to 8
  kGrey,      // CV_8UC1: colour weighted 0.299 R + 0.587 G + 0.114 B
  kUnchanged  // as stored: 1, 3 (BGR) or 4 (BGRA) channels; PNG keeps 16 bits
};
// Reads a PNG, JPEG or TIFF file (TIFF as 8 bits); throws InputError naming the file when
// it cannot.
cv::Mat read_image(const std::string& path, ImageMode mode);
// read_image(path, ImageMode::kColor).
cv::Mat read_color_image(const std::string& path);

// `bgr` (CV_8UC3) after JPEG compression at `quality` (1-100, libjpeg's scale) and decoding,
// as a camera's compressed stream delivers it. Throws InputError for another image type or
// quality.
cv::Mat jpeg_roundtrip(const cv::Mat& bgr, int quality);

// Colour-maps a depth image (metres, +inf = none) for people: near is warm, far is cold.
cv::Mat colorize_depth(const cv::Mat& depth_m, double max_m);

}  // namespace thicket::core
