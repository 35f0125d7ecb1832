#include "tiff_codec.h"

#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "thicket/core/errors.h"

namespace thicket::core::detail {
namespace {

// libtiff reports through process-wide handlers; each thread keeps its last message.
thread_local std::string tiff_message;

void tiff_error(const char* module, const char* fmt, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, fmt, ap);
  tiff_message = std::string(module ? module : "TIFF") + ": " + text;
}

void tiff_warning(const char*, const char*, va_list) {}

struct Memory {
  const std::string* bytes;
  toff_t at = 0;
};

tsize_t read_memory(thandle_t h, tdata_t out, tsize_t n) {
  auto* m = static_cast<Memory*>(h);
  const toff_t size = m->bytes->size();
  const toff_t take = m->at >= size ? 0 : std::min<toff_t>(static_cast<toff_t>(n), size - m->at);
  std::memcpy(out, m->bytes->data() + m->at, take);
  m->at += take;
  return static_cast<tsize_t>(take);
}

tsize_t write_nothing(thandle_t, tdata_t, tsize_t) { return 0; }

toff_t seek_memory(thandle_t h, toff_t off, int whence) {
  auto* m = static_cast<Memory*>(h);
  const toff_t base = whence == SEEK_CUR ? m->at : whence == SEEK_END ? m->bytes->size() : 0;
  m->at = base + off;
  return m->at;
}

int close_nothing(thandle_t) { return 0; }

toff_t size_of(thandle_t h) { return static_cast<Memory*>(h)->bytes->size(); }

int map_nothing(thandle_t, tdata_t*, toff_t*) { return 0; }

void unmap_nothing(thandle_t, tdata_t, toff_t) {}

}  // namespace

bool looks_like_tiff(const std::string& b) {
  if (b.size() < 4) return false;
  const bool le = b[0] == 'I' && b[1] == 'I' && (b[2] == 42 || b[2] == 43) && b[3] == 0;
  const bool be = b[0] == 'M' && b[1] == 'M' && b[2] == 0 && (b[3] == 42 || b[3] == 43);
  return le || be;
}

cv::Mat decode_tiff(const std::string& bytes, const std::string& path, ImageMode mode,
                    long long max_side_px) {
  TIFFSetErrorHandler(tiff_error);
  TIFFSetWarningHandler(tiff_warning);
  tiff_message = "malformed TIFF";
  Memory memory{&bytes};
  // "m": libtiff must not map the file (there is none); the callbacks read the bytes.
  std::unique_ptr<TIFF, void (*)(TIFF*)> tif(
      TIFFClientOpen(path.c_str(), "rm", &memory, read_memory, write_nothing, seek_memory,
                     close_nothing, size_of, map_nothing, unmap_nothing),
      TIFFClose);
  if (!tif) throw InputError(path + ": cannot read as TIFF (" + tiff_message + ")");
  std::uint32_t w = 0, h = 0;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h);
  if (w == 0 || h == 0 || w > max_side_px || h > max_side_px) {
    throw InputError(path + ": TIFF image of " + std::to_string(w) + "x" + std::to_string(h) +
                     " px; each side must be in [1, " + std::to_string(max_side_px) + "]");
  }
  char why[1024] = "";
  if (!TIFFRGBAImageOK(tif.get(), why)) {
    throw InputError(path + ": TIFF not readable as colour (" + std::string(why) + ")");
  }
  std::uint16_t extra = 0;
  std::uint16_t* extra_types = nullptr;
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_EXTRASAMPLES, &extra, &extra_types);
  // Not zero-filled (a tile of 10,000 px a side is 400 MB), and the first bad strip or tile
  // ends the read: a short file that claims a large image fails at once.
  const std::unique_ptr<std::uint32_t[]> raster(new std::uint32_t[static_cast<std::size_t>(w) * h]);
  if (!TIFFReadRGBAImageOriented(tif.get(), w, h, raster.get(), ORIENTATION_TOPLEFT, 1)) {
    throw InputError(path + ": cannot read as TIFF (" + tiff_message + ")");
  }
  // ABGR words (TIFFGetR and the rest) to OpenCV's BGRA bytes.
  cv::Mat bgra(static_cast<int>(h), static_cast<int>(w), CV_8UC4);
  for (std::uint32_t r = 0; r < h; ++r) {
    const std::uint32_t* in = raster.get() + static_cast<std::size_t>(r) * w;
    auto* out = bgra.ptr<cv::Vec4b>(static_cast<int>(r));
    for (std::uint32_t c = 0; c < w; ++c) {
      const std::uint32_t p = in[c];
      out[c] = cv::Vec4b(static_cast<uchar>(TIFFGetB(p)), static_cast<uchar>(TIFFGetG(p)),
                         static_cast<uchar>(TIFFGetR(p)), static_cast<uchar>(TIFFGetA(p)));
    }
  }
  cv::Mat out;
  if (mode == ImageMode::kGrey) {
    cv::cvtColor(bgra, out, cv::COLOR_BGRA2GRAY);
  } else if (mode == ImageMode::kUnchanged && extra > 0) {
    out = bgra;
  } else {
    cv::cvtColor(bgra, out, cv::COLOR_BGRA2BGR);
  }
  return out;
}

}  // namespace thicket::core::detail
