// A float matrix as a small binary file: the feature and label caches of a data set.
// Layout: 8-byte magic "THKMAT01", int64 rows, int64 cols (little-endian), then rows * cols
// float32 values row by row.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace thicket::core {

// Writes a CV_32FC1 matrix; throws InputError when the file cannot be written.
void write_float_matrix(const std::string& path, const cv::Mat& m);
// Reads a matrix written by write_float_matrix; a wrong magic, an absurd size or a truncated
// file is an InputError naming the file.
cv::Mat read_float_matrix(const std::string& path);

}  // namespace thicket::core
