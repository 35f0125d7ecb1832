#include "thicket/core/matrix_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "thicket/core/errors.h"

namespace thicket::core {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("thicket_matrix_" + name)).string();
}

TEST(MatrixIo, RoundTrip) {
  cv::Mat m(7, 5, CV_32F);
  cv::randu(m, -3.0, 3.0);
  m.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  const std::string path = temp_path("roundtrip.bin");
  write_float_matrix(path, m);
  const cv::Mat back = read_float_matrix(path);
  ASSERT_EQ(back.size(), m.size());
  EXPECT_EQ(std::memcmp(back.data, m.data, m.total() * sizeof(float)), 0);
  std::filesystem::remove(path);
}

TEST(MatrixIo, RejectsTruncatedAndForeignFiles) {
  cv::Mat m(10, 10, CV_32F, cv::Scalar(1.0f));
  const std::string path = temp_path("trunc.bin");
  write_float_matrix(path, m);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 4);
  EXPECT_THROW(read_float_matrix(path), InputError);
  {
    std::ofstream out(path, std::ios::binary);
    out << "hello, not a matrix at all";
  }
  EXPECT_THROW(read_float_matrix(path), InputError);
  std::filesystem::remove(path);
  EXPECT_THROW(read_float_matrix(path), InputError);
}

TEST(MatrixIo, AWriteThatFailsOnlyWhenFlushedIsAnError) {
  // /dev/full accepts the open and fails every write with ENOSPC; a small matrix stays in the
  // stream's buffer until the file is closed, so only a checked close sees the failure.
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const cv::Mat m(2, 2, CV_32F, cv::Scalar(1.0f));
  EXPECT_THROW(write_float_matrix("/dev/full", m), InputError);
}

}  // namespace
}  // namespace thicket::core
