#include "thicket/core/matrix_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fd_write.h"
#include "thicket/core/errors.h"
#include "thicket/core/output.h"

namespace thicket::core {
namespace {
constexpr char kMagic[8] = {'T', 'H', 'K', 'M', 'A', 'T', '0', '1'};
}

void write_float_matrix(const std::string& path, const cv::Mat& m) {
  CV_Assert(m.type() == CV_32FC1);
  DurableFile out(path);
  const std::int64_t dims[2] = {m.rows, m.cols};
  out.write(std::string_view(kMagic, sizeof kMagic));
  out.write(std::string_view(reinterpret_cast<const char*>(dims), sizeof dims));
  for (int r = 0; r < m.rows; ++r) {
    out.write(std::string_view(reinterpret_cast<const char*>(m.ptr<float>(r)),
                               static_cast<std::size_t>(m.cols) * sizeof(float)));
  }
  out.close();
}

FloatMatrixReader::FloatMatrixReader(const std::string& path)
    : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw InputError(path + ": cannot open");
  char magic[8] = {};
  std::int64_t dims[2] = {0, 0};
  in_.read(magic, sizeof magic);
  in_.read(reinterpret_cast<char*>(dims), sizeof dims);
  if (!in_ || std::memcmp(magic, kMagic, sizeof magic) != 0) {
    throw InputError(path + ": not a thicket matrix file");
  }
  const auto payload =
      static_cast<std::uintmax_t>(std::filesystem::file_size(path)) - sizeof magic - sizeof dims;
  if (dims[0] < 0 || dims[1] < 0 || dims[0] > (1 << 30) || dims[1] > (1 << 20) ||
      static_cast<std::uintmax_t>(dims[0] * dims[1]) * sizeof(float) != payload) {
    throw InputError(path + ": size " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) +
                     " does not match the file length (truncated?)");
  }
  rows_ = dims[0];
  cols_ = dims[1];
  next_row_ = 0;
}

void FloatMatrixReader::read_rows(std::int64_t first, std::int64_t count, float* dst) {
  if (first < 0 || count < 0 || first + count > rows_) {
    throw InputError(path_ + ": rows " + std::to_string(first) + " to " +
                     std::to_string(first + count) + " of " + std::to_string(rows_));
  }
  if (count == 0 || cols_ == 0) return;
  const std::int64_t row_bytes = cols_ * static_cast<std::int64_t>(sizeof(float));
  if (first != next_row_) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(sizeof kMagic + 2 * sizeof(std::int64_t) +
                                          static_cast<std::uint64_t>(first * row_bytes)));
  }
  in_.read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(count * row_bytes));
  if (!in_) {
    next_row_ = -1;
    throw InputError(path_ + ": truncated (changed while it was read?)");
  }
  next_row_ = first + count;
}

cv::Mat read_float_matrix(const std::string& path) {
  FloatMatrixReader reader(path);
  cv::Mat m(static_cast<int>(reader.rows()), static_cast<int>(reader.cols()), CV_32FC1);
  if (m.total() > 0) {
    try {
      reader.read_rows(0, reader.rows(), m.ptr<float>());
    } catch (const InputError&) {
      throw InputError(path + ": truncated");
    }
  }
  return m;
}

FloatMatrixWriter::FloatMatrixWriter(const std::string& path, std::int64_t rows, std::int64_t cols)
    : path_(path), rows_(rows), cols_(cols) {
  if (rows < 0 || cols < 0) throw InputError(path + ": negative size");
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create");
  char header[sizeof kMagic + 2 * sizeof(std::int64_t)];
  const std::int64_t dims[2] = {rows, cols};
  std::memcpy(header, kMagic, sizeof kMagic);
  std::memcpy(header + sizeof kMagic, dims, sizeof dims);
  if (!detail::write_fully(fd_, header, sizeof header, 0)) fail("write failed");
}

FloatMatrixWriter::~FloatMatrixWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void FloatMatrixWriter::fail(const std::string& what) {
  const int err = errno;
  throw InputError(user_path(path_).string() + ": " + what +
                   (err ? std::string(" (") + std::strerror(err) + ")" : ""));
}

void FloatMatrixWriter::write_rows(std::int64_t first, std::int64_t count, const float* src) {
  if (first < 0 || count < 0 || first + count > rows_) {
    errno = 0;
    fail("rows " + std::to_string(first) + " to " + std::to_string(first + count) + " of " +
         std::to_string(rows_));
  }
  const auto* bytes = reinterpret_cast<const char*>(src);
  const std::size_t total = static_cast<std::size_t>(count * cols_) * sizeof(float);
  const auto at = static_cast<off_t>(sizeof kMagic + 2 * sizeof(std::int64_t) +
                                     static_cast<std::size_t>(first * cols_) * sizeof(float));
  if (!detail::write_fully(fd_, bytes, total, at)) fail("write failed");
  written_ += count;
}

void FloatMatrixWriter::close() {
  if (fd_ < 0) return;
  if (written_.load() != rows_) {
    errno = 0;
    fail(std::to_string(written_.load()) + " of " + std::to_string(rows_) + " rows written");
  }
  if (::fsync(fd_) != 0) fail("write failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("write failed");
}

}  // namespace thicket::core
