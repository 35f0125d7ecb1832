#include "thicket/core/matrix_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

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

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(MatrixIo, RowsWrittenOutOfOrderFromTwoThreadsAreTheWholeMatrixFile) {
  cv::Mat m(600, 13, CV_32F);
  cv::randu(m, -3.0, 3.0);
  const std::string whole = temp_path("whole.bin"), parts = temp_path("parts.bin");
  write_float_matrix(whole, m);
  {
    FloatMatrixWriter w(parts, m.rows, m.cols);
    // Blocks of 30 rows, odd ones from one thread backwards, even ones from another.
    auto body = [&](int parity) {
      for (int b = 19; b >= 0; --b) {
        if (b % 2 == parity) w.write_rows(30 * b, 30, m.ptr<float>(30 * b));
      }
    };
    std::thread a(body, 0), c(body, 1);
    a.join();
    c.join();
    w.close();
  }
  EXPECT_EQ(bytes_of(parts), bytes_of(whole));
  // Read back a range at a time, forwards and after a seek.
  FloatMatrixReader r(parts);
  EXPECT_EQ(r.rows(), 600);
  EXPECT_EQ(r.cols(), 13);
  std::vector<float> buf(7 * 13);
  r.read_rows(100, 7, buf.data());
  EXPECT_EQ(std::memcmp(buf.data(), m.ptr<float>(100), buf.size() * sizeof(float)), 0);
  r.read_rows(107, 7, buf.data());
  EXPECT_EQ(std::memcmp(buf.data(), m.ptr<float>(107), buf.size() * sizeof(float)), 0);
  r.read_rows(3, 7, buf.data());
  EXPECT_EQ(std::memcmp(buf.data(), m.ptr<float>(3), buf.size() * sizeof(float)), 0);
  EXPECT_THROW(r.read_rows(595, 7, buf.data()), InputError);
  // A file cut short after it was opened: the read that runs past its end fails.
  std::filesystem::resize_file(parts, std::filesystem::file_size(parts) - 13 * 4 * 10);
  EXPECT_NO_THROW(r.read_rows(0, 7, buf.data()));
  EXPECT_THROW(r.read_rows(593, 7, buf.data()), InputError);
  std::filesystem::remove(whole);
  std::filesystem::remove(parts);
}

TEST(MatrixIo, AWriterWithRowsNeverWrittenFailsToClose) {
  const std::string path = temp_path("holes.bin");
  const cv::Mat m(10, 2, CV_32F, cv::Scalar(1.0f));
  FloatMatrixWriter w(path, 10, 2);
  w.write_rows(0, 9, m.ptr<float>());
  EXPECT_THROW(w.write_rows(9, 2, m.ptr<float>()), InputError);  // beyond the rows
  try {
    w.close();
    FAIL() << "closed with a row missing";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("9 of 10 rows"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  if (std::filesystem::exists("/dev/full")) {
    EXPECT_THROW(
        {
          FloatMatrixWriter full("/dev/full", 4, 1);  // the header or the rows: ENOSPC
          full.write_rows(0, 4, m.ptr<float>());
        },
        InputError);
  }
}

}  // namespace
}  // namespace thicket::core
