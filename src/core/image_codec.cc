// PNG through libpng and JPEG through libjpeg(-turbo), with the transforms OpenCV's own
// decoders apply (so that images read as they did through cv::imread): 16-bit channels cut
// to 8, palettes and low bit depths expanded, alpha dropped for colour and grey, grey from
// colour with the weights 0.299, 0.587 (libpng's rgb_to_gray). Not cv::imread: OpenCV's
// imgcodecs brings GDAL, GDCM and 130 more shared libraries, a tenth of a second at every
// start of every program.
#include <jpeglib.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"

namespace thicket::core {
namespace {

constexpr long long kMaxImageSidePx = 1 << 15;

std::string read_bytes(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a folder, not an image");
  if (!std::filesystem::exists(path)) throw InputError(path + ": cannot read: no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: the file does not open");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool size_fits(long long w, long long h) {
  return w > 0 && h > 0 && w <= kMaxImageSidePx && h <= kMaxImageSidePx;
}

InputError size_error(const std::string& path, long long w, long long h) {
  return InputError(path + ": image of " + std::to_string(w) + "x" + std::to_string(h) +
                    " px; each side must be in [1, " + std::to_string(kMaxImageSidePx) + "]");
}

// ---- PNG ----

struct PngInput {
  const std::string* bytes;
  std::size_t at;
};

void png_error_jump(png_structp png, png_const_charp message) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  *what = message ? message : "malformed PNG";
  png_longjmp(png, 1);
}

void png_warning_ignore(png_structp, png_const_charp) {}

void png_read_memory(png_structp png, png_bytep out, png_size_t n) {
  auto* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (in->at + n > in->bytes->size()) png_error(png, "truncated PNG data");
  std::memcpy(out, in->bytes->data() + in->at, n);
  in->at += n;
}

cv::Mat decode_png(const std::string& bytes, const std::string& path, ImageMode mode) {
  std::string error;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, png_error_jump, png_warning_ignore);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    throw InputError(path + ": cannot start a PNG reader");
  }
  PngInput input{&bytes, 0};
  cv::Mat image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": cannot read as a PNG image (" + error + ")");
  }
  png_set_read_fn(png, &input, png_read_memory);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info);
  const int type = png_get_color_type(png, info);
  if (!size_fits(w, h)) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw size_error(path, w, h);
  }
  const bool file_colour = (type & PNG_COLOR_MASK_COLOR) != 0;
  const bool file_alpha =
      (type & PNG_COLOR_MASK_ALPHA) != 0 || png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  const bool keep_16 = mode == ImageMode::kUnchanged && depth == 16;
  if (depth == 16 && !keep_16) png_set_strip_16(png);
  if (keep_16) png_set_swap(png);  // PNG is big-endian; cv::Mat 16U is native (little) here
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  bool colour = file_colour, alpha = false;
  if (mode == ImageMode::kUnchanged) {
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    alpha = file_alpha;
  } else {
    png_set_strip_alpha(png);
    if (mode == ImageMode::kGrey && file_colour) {
      png_set_rgb_to_gray(png, 1, 0.299, 0.587);
      colour = false;
    } else if (mode == ImageMode::kColor && !file_colour) {
      png_set_gray_to_rgb(png);
      colour = true;
    }
  }
  if (colour) png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = (colour ? 3 : 1) + (alpha ? 1 : 0);
  if (static_cast<int>(png_get_channels(png, info)) != channels) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(path + ": unexpected PNG channel layout");
  }
  image.create(static_cast<int>(h), static_cast<int>(w),
               CV_MAKETYPE(keep_16 ? CV_16U : CV_8U, channels));
  rows.resize(h);
  for (png_uint_32 r = 0; r < h; ++r) rows[r] = image.ptr<png_byte>(static_cast<int>(r));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

std::string encode_png(const cv::Mat& image, const std::string& path) {
  const int channels = image.channels();
  const int depth = image.depth();
  if ((depth != CV_8U && depth != CV_16U) || channels < 1 || channels > 4 || channels == 2 ||
      image.empty()) {
    throw InputError(path + ": cannot encode an image of OpenCV type " +
                     std::to_string(image.type()) + " as PNG (8 or 16 bits, 1, 3 or 4 channels)");
  }
  std::string error, out;
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_error_jump, png_warning_ignore);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw InputError(path + ": cannot start a PNG writer");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": cannot encode as PNG (" + error + ")");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      nullptr);
  const int type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                   : channels == 3 ? PNG_COLOR_TYPE_RGB
                                   : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), depth == CV_16U ? 16 : 8, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // OpenCV's settings for speed: the Sub filter, zlib level 1, run-length strategy.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, 3 /* Z_RLE */);
  png_write_info(png, info);
  if (channels >= 3) png_set_bgr(png);
  if (depth == CV_16U) png_set_swap(png);
  for (int r = 0; r < image.rows; ++r) {
    rows[static_cast<std::size_t>(r)] = const_cast<png_bytep>(image.ptr<png_byte>(r));
  }
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

// ---- JPEG ----

struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void jpeg_error_jump(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

void jpeg_warning_ignore(j_common_ptr, int) {}

cv::Mat decode_jpeg(const std::string& bytes, const std::string& path, ImageMode mode) {
  jpeg_decompress_struct d{};
  JpegError err{};
  d.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_error_jump;
  err.mgr.emit_message = jpeg_warning_ignore;
  cv::Mat image;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&d);
    throw InputError(path + ": cannot read as a JPEG image (" + std::string(err.message) + ")");
  }
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&d, TRUE);
  if (!size_fits(d.image_width, d.image_height)) {
    const auto w = d.image_width, h = d.image_height;
    jpeg_destroy_decompress(&d);
    throw size_error(path, w, h);
  }
  const bool file_grey = d.jpeg_color_space == JCS_GRAYSCALE;
  if (d.jpeg_color_space == JCS_CMYK || d.jpeg_color_space == JCS_YCCK) {
    jpeg_destroy_decompress(&d);
    throw InputError(path + ": a CMYK JPEG; expected colour or grey");
  }
  const bool grey = mode == ImageMode::kGrey || (mode == ImageMode::kUnchanged && file_grey);
  d.out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&d);
  image.create(static_cast<int>(d.output_height), static_cast<int>(d.output_width),
               grey ? CV_8UC1 : CV_8UC3);
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = image.ptr<JSAMPLE>(static_cast<int>(d.output_scanline));
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  jpeg_destroy_decompress(&d);
  return image;
}

bool starts_with(const std::string& bytes, const char* magic, std::size_t n) {
  return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

}  // namespace

cv::Mat read_image(const std::string& path, ImageMode mode) {
  const std::string bytes = read_bytes(path);
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n", 8)) return decode_png(bytes, path, mode);
  if (starts_with(bytes, "\xff\xd8\xff", 3)) return decode_jpeg(bytes, path, mode);
  throw InputError(path + ": cannot read as an image (expected PNG or JPEG)");
}

cv::Mat read_color_image(const std::string& path) { return read_image(path, ImageMode::kColor); }

void write_image(const std::string& path, const cv::Mat& image, const std::string& ext) {
  if (ext != ".png")
    throw InputError(path + ": cannot encode an image as '" + ext + "' (use .png)");
  write_file(path, encode_png(image, path));
}

}  // namespace thicket::core
