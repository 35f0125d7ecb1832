#include "thicket/core/flow_io.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/video/tracking.hpp>

#include "thicket/core/errors.h"

namespace thicket::core {
namespace {

constexpr float kFloTag = 202021.25f;
constexpr std::int64_t kMaxSidePx = 100000;
constexpr std::int64_t kMaxPixels = std::int64_t{1} << 28;

static_assert(std::endian::native == std::endian::little,
              ".flo is little-endian; this reader (and OpenCV's) assumes a little-endian machine");

}  // namespace

// OpenCV reads and writes the format (cv::readOpticalFlow, cv::writeOpticalFlow) but says
// nothing of why a file fails: the header and the size are checked here first.

cv::Mat read_flo(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the flow file");
  char header[12];
  if (!in.read(header, sizeof header)) {
    throw InputError(path + ": truncated .flo file (shorter than its 12-byte header)");
  }
  float tag = 0;
  std::int32_t w = 0, h = 0;
  std::memcpy(&tag, header, 4);
  std::memcpy(&w, header + 4, 4);
  std::memcpy(&h, header + 8, 4);
  if (tag != kFloTag) {
    throw InputError(path + ": not a .flo file (tag is not 202021.25)");
  }
  if (w < 1 || h < 1 || w > kMaxSidePx || h > kMaxSidePx ||
      static_cast<std::int64_t>(w) * h > kMaxPixels) {
    throw InputError(path + ": .flo size " + std::to_string(w) + "x" + std::to_string(h) +
                     " is not plausible");
  }
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  const std::uint64_t want = 12 + static_cast<std::uint64_t>(w) * h * 8;
  if (!ec && file_bytes < want) {
    throw InputError(path + ": truncated .flo file (" + std::to_string(file_bytes) + " bytes, a " +
                     std::to_string(w) + "x" + std::to_string(h) + " flow needs " +
                     std::to_string(want) + ")");
  }
  if (!ec && file_bytes > want) {
    throw InputError(path + ": .flo file has " + std::to_string(file_bytes - want) +
                     " bytes after the " + std::to_string(w) + "x" + std::to_string(h) + " flow");
  }
  in.close();
  cv::Mat flow = cv::readOpticalFlow(path);
  if (flow.type() != CV_32FC2 || flow.cols != w || flow.rows != h) {
    throw InputError(path + ": truncated .flo file (OpenCV could not read its " +
                     std::to_string(w) + "x" + std::to_string(h) + " flow)");
  }
  return flow;
}

void write_flo(const std::string& path, const cv::Mat& flow) {
  if (flow.type() != CV_32FC2 || flow.empty()) {
    throw InputError(path + ": a .flo file holds a non-empty two-channel float flow");
  }
  bool written = false;
  try {
    written = cv::writeOpticalFlow(path, flow);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw InputError(path + ": cannot write");
}

}  // namespace thicket::core
