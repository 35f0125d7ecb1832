// A float matrix as a small binary file: the feature and label caches of a data set.
// Layout: 8-byte magic "THKMAT01", int64 rows, int64 cols (little-endian), then rows * cols
// float32 values row by row.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

namespace thicket::core {

// Writes a CV_32FC1 matrix; throws InputError when the file cannot be written.
void write_float_matrix(const std::string& path, const cv::Mat& m);
// Reads a matrix written by write_float_matrix; a wrong magic, an absurd size or a truncated
// file is an InputError naming the file.
cv::Mat read_float_matrix(const std::string& path);

// A matrix file read a range of rows at a time with ordinary buffered reads (not mapped: the
// pages read are the kernel's cache, not the process's resident memory), so that a file
// larger than memory can be passed over in blocks.
class FloatMatrixReader {
 public:
  // Opens and checks the file as read_float_matrix does (magic, size against the length).
  explicit FloatMatrixReader(const std::string& path);

  std::int64_t rows() const { return rows_; }
  std::int64_t cols() const { return cols_; }
  const std::string& path() const { return path_; }

  // Rows [first, first + count) into dst (count * cols floats, row by row); consecutive
  // ranges read on without seeking. InputError naming the file for a range beyond the rows
  // or a file cut short since it was opened.
  void read_rows(std::int64_t first, std::int64_t count, float* dst);

 private:
  std::string path_;
  std::ifstream in_;
  std::int64_t rows_ = 0, cols_ = 0;
  std::int64_t next_row_ = -1;  // the row the stream is at (-1: unknown)
};

// A matrix file of known size written a range of rows at a time, in any order and from any
// thread (positional writes), so that a matrix larger than memory is never held whole: the
// feature caches of `dataset generate`. The same bytes as write_float_matrix.
class FloatMatrixWriter {
 public:
  // Creates (or truncates) the file; InputError naming it when it cannot.
  FloatMatrixWriter(const std::string& path, std::int64_t rows, std::int64_t cols);
  ~FloatMatrixWriter();
  FloatMatrixWriter(const FloatMatrixWriter&) = delete;
  FloatMatrixWriter& operator=(const FloatMatrixWriter&) = delete;

  // Rows [first, first + count) from src (count * cols floats, row by row); each row once.
  // Safe to call from several threads for disjoint rows. InputError naming the file for a
  // range beyond the rows or a failed write (a full disk).
  void write_rows(std::int64_t first, std::int64_t count, const float* src);
  // Flushes to disk and closes; InputError when a row was never written or the sync fails.
  void close();

 private:
  [[noreturn]] void fail(const std::string& what);

  std::string path_;
  int fd_ = -1;
  std::int64_t rows_ = 0, cols_ = 0;
  std::atomic<std::int64_t> written_{0};  // rows written
};

}  // namespace thicket::core
