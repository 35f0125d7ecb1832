#include "thicket/core/matrix_io.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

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

cv::Mat read_float_matrix(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  char magic[8] = {};
  std::int64_t dims[2] = {0, 0};
  in.read(magic, sizeof magic);
  in.read(reinterpret_cast<char*>(dims), sizeof dims);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0) {
    throw InputError(path + ": not a thicket matrix file");
  }
  const auto payload =
      static_cast<std::uintmax_t>(std::filesystem::file_size(path)) - sizeof magic - sizeof dims;
  if (dims[0] < 0 || dims[1] < 0 || dims[0] > (1 << 30) || dims[1] > (1 << 20) ||
      static_cast<std::uintmax_t>(dims[0] * dims[1]) * sizeof(float) != payload) {
    throw InputError(path + ": size " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) +
                     " does not match the file length (truncated?)");
  }
  cv::Mat m(static_cast<int>(dims[0]), static_cast<int>(dims[1]), CV_32FC1);
  if (m.total() > 0) {
    in.read(reinterpret_cast<char*>(m.data), static_cast<std::streamsize>(payload));
    if (!in) throw InputError(path + ": truncated");
  }
  return m;
}

}  // namespace thicket::core
