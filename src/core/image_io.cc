#include "thicket/core/image_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"

namespace thicket::core {
namespace {
constexpr long long kMaxPfmSidePx = 1 << 15;  // 32768 px a side
}  // namespace

// "Pf\n<w> <h>\n-1\n", rows from the bottom, little-endian: what OpenCV's encoder writes. Not
// cv::imencode, which encodes PFM through a temporary file and ignores a failed write to it
// (a full /tmp gave a short image and exit 0).
void write_pfm(const std::string& path, const cv::Mat& image) {
  CV_Assert(image.type() == CV_32FC1);
  std::string bytes =
      "Pf\n" + std::to_string(image.cols) + " " + std::to_string(image.rows) + "\n-1\n";
  const std::size_t row_bytes = static_cast<std::size_t>(image.cols) * sizeof(float);
  for (int r = image.rows - 1; r >= 0; --r) {
    const char* row = reinterpret_cast<const char*>(image.ptr<float>(r));
    const std::size_t at = bytes.size();
    bytes.append(row, row_bytes);
    if constexpr (std::endian::native == std::endian::big) {
      for (std::size_t i = at; i < bytes.size(); i += sizeof(float)) {
        std::reverse(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                     bytes.begin() + static_cast<std::ptrdiff_t>(i + sizeof(float)));
      }
    }
  }
  write_file(path, bytes);
}

// Not cv::imread: OpenCV divides the values by |scale| and gives no reason for a bad file;
// this reader keeps the values as stored (Middlebury writes scale -1 or 1 anyway).
cv::Mat read_pfm(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a folder, not a PFM file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  // Three header lines (LF or CRLF): "Pf", "<width> <height>", "<scale>".
  const auto header_line = [&](const char* what) {
    std::string line;
    if (!std::getline(in, line) || line.size() > 64) {
      throw InputError(path + ": not a PFM file (no " + what + " line in its header)");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  };
  const std::string magic = header_line("'Pf'");
  if (magic == "PF") throw InputError(path + ": a colour PFM (PF); expected greyscale (Pf)");
  if (magic != "Pf") throw InputError(path + ": not a greyscale PFM (its first line is not 'Pf')");
  std::istringstream size_line(header_line("size"));
  long long w = 0, h = 0;
  std::string rest;
  if (!(size_line >> w >> h) || (size_line >> rest) || w <= 0 || h <= 0 || w > kMaxPfmSidePx ||
      h > kMaxPfmSidePx) {
    throw InputError(path + ": PFM size line must be '<width> <height>', each in [1, " +
                     std::to_string(kMaxPfmSidePx) + "] px");
  }
  std::istringstream scale_line(header_line("scale"));
  double scale = 0;
  if (!(scale_line >> scale) || (scale_line >> rest) || !std::isfinite(scale) || scale == 0) {
    throw InputError(path +
                     ": PFM scale line must be one finite, non-zero number (-1: little-"
                     "endian, 1: big-endian)");
  }
  // Check the size the header claims against the file before allocating it.
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff data_bytes = in.tellg() - data_start;
  in.seekg(data_start);
  const unsigned long long need = 4ull * static_cast<unsigned long long>(w * h);
  if (data_bytes < 0 || static_cast<unsigned long long>(data_bytes) != need) {
    const bool short_data = data_bytes < 0 || static_cast<unsigned long long>(data_bytes) < need;
    throw InputError(
        path + (short_data ? ": truncated PFM data (" : ": trailing bytes after the PFM data (") +
        std::to_string(w) + "x" + std::to_string(h) + " floats need " + std::to_string(need) +
        " bytes, the file has " + std::to_string(data_bytes) + ")");
  }
  cv::Mat image(static_cast<int>(h), static_cast<int>(w), CV_32FC1);
  std::vector<char> row(static_cast<std::size_t>(w) * 4);
  const bool swap = scale > 0;  // positive scale: big-endian
  for (int r = static_cast<int>(h) - 1; r >= 0; --r) {
    if (!in.read(row.data(), static_cast<std::streamsize>(row.size()))) {
      throw InputError(path + ": truncated PFM data");
    }
    if (swap) {
      for (std::size_t i = 0; i < row.size(); i += 4) {
        std::swap(row[i], row[i + 3]);
        std::swap(row[i + 1], row[i + 2]);
      }
    }
    std::memcpy(image.ptr<float>(r), row.data(), row.size());
  }
  return image;
}

cv::Mat colorize_depth(const cv::Mat& depth_m, double max_m) {
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat grey(depth_m.size(), CV_8UC1);
  cv::Mat none(depth_m.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < depth_m.rows; ++r) {
    for (int c = 0; c < depth_m.cols; ++c) {
      float d = depth_m.at<float>(r, c);
      if (!std::isfinite(d)) {
        none.at<uchar>(r, c) = 255;
        d = static_cast<float>(max_m);
      }
      grey.at<uchar>(r, c) =
          static_cast<uchar>(255.0 * (1.0 - std::min(1.0, std::max(0.0, d / max_m))));
    }
  }
  cv::Mat color;
  cv::applyColorMap(grey, color, cv::COLORMAP_JET);
  color.setTo(cv::Scalar(40, 20, 20), none);
  return color;
}

}  // namespace thicket::core
