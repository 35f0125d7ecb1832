// PNG through libpng and JPEG through libjpeg(-turbo), with the transforms OpenCV's own
// decoders apply (so that images read as they did through cv::imread): 16-bit channels cut
// to 8, palettes and low bit depths expanded, alpha dropped for colour and grey, grey from
// colour with the weights 0.299, 0.587 (libpng's rgb_to_gray). Not cv::imread: OpenCV's
// imgcodecs brings GDAL, GDCM and 130 more shared libraries, a tenth of a second at every
// start of every program.
#include <jerror.h>
#include <jpeglib.h>
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <system_error>
#include <vector>

#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/input_file.h"
#include "thicket/core/output.h"
#include "tiff_codec.h"

namespace thicket::core {
namespace {

constexpr long long kMaxImageSidePx = 1 << 15;

std::string read_bytes(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": cannot read: no such file");
  return read_input_file(path, "PNG, JPEG or TIFF image");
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

// What decode_png's reader gives once its transforms are set.
struct PngLayout {
  png_uint_32 width = 0, height = 0;
  int depth = 8;  // 8 or 16 bits a channel
  int channels = 0;
};

// The libpng calls that may jump back (png_error) run in frames that own no C++ object, so
// that the jump skips no destructor and leaves no object of indeterminate value behind.
bool png_prepare(png_structp png, png_infop info, PngInput* input, ImageMode mode, PngLayout* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, input, png_read_memory);
  png_read_info(png, info);
  const int depth = png_get_bit_depth(png, info);
  const int type = png_get_color_type(png, info);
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
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->depth = keep_16 ? 16 : 8;
  out->channels = (colour ? 3 : 1) + (alpha ? 1 : 0);
  if (static_cast<int>(png_get_channels(png, info)) != out->channels) out->channels = -1;
  return true;
}

bool png_read_rows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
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
  const auto fail = [&](const InputError& e) {
    png_destroy_read_struct(&png, &info, nullptr);
    return e;
  };
  const auto unreadable = [&] {
    return InputError(path + ": cannot read as a PNG image (" + error + ")");
  };
  PngInput input{&bytes, 0};
  PngLayout layout;
  if (!png_prepare(png, info, &input, mode, &layout)) throw fail(unreadable());
  if (!size_fits(layout.width, layout.height)) {
    throw fail(size_error(path, layout.width, layout.height));
  }
  if (layout.channels < 0) throw fail(InputError(path + ": unexpected PNG channel layout"));
  cv::Mat image(static_cast<int>(layout.height), static_cast<int>(layout.width),
                CV_MAKETYPE(layout.depth == 16 ? CV_16U : CV_8U, layout.channels));
  std::vector<png_bytep> rows(layout.height);
  for (png_uint_32 r = 0; r < layout.height; ++r) {
    rows[r] = image.ptr<png_byte>(static_cast<int>(r));
  }
  if (!png_read_rows(png, rows.data())) throw fail(unreadable());
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

// The header and rows of an image already checked by encode_png; false when libpng failed.
bool png_write_all(png_structp png, png_infop info, std::string* out, png_uint_32 width,
                   png_uint_32 height, int depth_bits, int type, bool bgr, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(
      png, out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, width, height, depth_bits, type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // OpenCV's settings for speed: the Sub filter, zlib level 1, run-length strategy.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, 3 /* Z_RLE */);
  png_write_info(png, info);
  if (bgr) png_set_bgr(png);
  if (depth_bits == 16) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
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
  for (int r = 0; r < image.rows; ++r) {
    rows[static_cast<std::size_t>(r)] = const_cast<png_bytep>(image.ptr<png_byte>(r));
  }
  const int type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                   : channels == 3 ? PNG_COLOR_TYPE_RGB
                                   : PNG_COLOR_TYPE_RGB_ALPHA;
  const bool ok = png_write_all(png, info, &out, static_cast<png_uint_32>(image.cols),
                                static_cast<png_uint_32>(image.rows), depth == CV_16U ? 16 : 8,
                                type, channels >= 3, rows.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw InputError(path + ": cannot encode as PNG (" + error + ")");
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

// Warnings are ignored but those of data that ends before the image does (libjpeg fills the
// rest with grey): the file ran out, or a marker came in the middle of the scan.
void jpeg_warning_truncated_fails(j_common_ptr c, int level) {
  if (level < 0 && (c->err->msg_code == JWRN_JPEG_EOF || c->err->msg_code == JWRN_HIT_MARKER)) {
    jpeg_error_jump(c);
  }
}

// The libjpeg calls that may jump back (error_exit), in frames that own no C++ object.
// jpeg_header leaves the decompressor started with its output size and colour space set.
bool jpeg_header(jpeg_decompress_struct* d, JpegError* err, const std::string* bytes,
                 ImageMode mode, bool* cmyk) {
  if (setjmp(err->jump)) return false;
  jpeg_create_decompress(d);
  jpeg_mem_src(d, reinterpret_cast<const unsigned char*>(bytes->data()),
               static_cast<unsigned long>(bytes->size()));
  jpeg_read_header(d, TRUE);
  *cmyk = d->jpeg_color_space == JCS_CMYK || d->jpeg_color_space == JCS_YCCK;
  if (*cmyk || !size_fits(d->image_width, d->image_height)) return true;
  const bool file_grey = d->jpeg_color_space == JCS_GRAYSCALE;
  const bool grey = mode == ImageMode::kGrey || (mode == ImageMode::kUnchanged && file_grey);
  d->out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(d);
  return true;
}

bool jpeg_rows(jpeg_decompress_struct* d, JpegError* err, unsigned char* data, std::size_t step) {
  if (setjmp(err->jump)) return false;
  while (d->output_scanline < d->output_height) {
    JSAMPROW row = data + step * d->output_scanline;
    jpeg_read_scanlines(d, &row, 1);
  }
  jpeg_finish_decompress(d);
  return true;
}

cv::Mat decode_jpeg(const std::string& file_bytes, const std::string& path, ImageMode mode) {
  // A file that lacks only its end marker (EOI), as some writers leave it, has all its data:
  // given the marker, it decodes without a warning; one cut short still runs out mid-scan.
  const bool has_eoi =
      file_bytes.size() >= 2 && file_bytes.compare(file_bytes.size() - 2, 2, "\xff\xd9") == 0;
  const std::string with_eoi = has_eoi ? std::string() : file_bytes + "\xff\xd9";
  const std::string& bytes = has_eoi ? file_bytes : with_eoi;
  jpeg_decompress_struct d{};
  JpegError err{};
  d.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_error_jump;
  err.mgr.emit_message = jpeg_warning_truncated_fails;
  const auto fail = [&](const InputError& e) {
    jpeg_destroy_decompress(&d);
    return e;
  };
  const auto unreadable = [&] {
    return InputError(path + ": cannot read as a JPEG image (" + std::string(err.message) + ")");
  };
  bool cmyk = false;
  if (!jpeg_header(&d, &err, &bytes, mode, &cmyk)) throw fail(unreadable());
  if (cmyk) throw fail(InputError(path + ": a CMYK JPEG; expected colour or grey"));
  if (!size_fits(d.image_width, d.image_height)) {
    throw fail(size_error(path, d.image_width, d.image_height));
  }
  cv::Mat image(static_cast<int>(d.output_height), static_cast<int>(d.output_width),
                d.output_components == 1 ? CV_8UC1 : CV_8UC3);
  if (!jpeg_rows(&d, &err, image.ptr<unsigned char>(), image.step)) throw fail(unreadable());
  jpeg_destroy_decompress(&d);
  return image;
}

// The libjpeg calls of an encode, in a frame that owns no C++ object: the compressed bytes
// land in *out and *size (malloc'd by libjpeg, the caller frees them).
bool jpeg_encode_rows(jpeg_compress_struct* c, JpegError* err, const cv::Mat* bgr, int quality,
                      unsigned char** out, unsigned long* size) {
  if (setjmp(err->jump)) return false;
  jpeg_create_compress(c);
  jpeg_mem_dest(c, out, size);
  c->image_width = static_cast<JDIMENSION>(bgr->cols);
  c->image_height = static_cast<JDIMENSION>(bgr->rows);
  c->input_components = 3;
  c->in_color_space = JCS_EXT_BGR;
  jpeg_set_defaults(c);
  jpeg_set_quality(c, quality, TRUE);
  jpeg_start_compress(c, TRUE);
  while (c->next_scanline < c->image_height) {
    JSAMPROW row =
        const_cast<unsigned char*>(bgr->ptr<unsigned char>(static_cast<int>(c->next_scanline)));
    jpeg_write_scanlines(c, &row, 1);
  }
  jpeg_finish_compress(c);
  return true;
}

std::string encode_jpeg(const cv::Mat& bgr, int quality) {
  jpeg_compress_struct c{};
  JpegError err{};
  c.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_error_jump;
  err.mgr.emit_message = jpeg_warning_ignore;
  unsigned char* out = nullptr;
  unsigned long size = 0;
  const bool ok = jpeg_encode_rows(&c, &err, &bgr, quality, &out, &size);
  jpeg_destroy_compress(&c);
  std::string bytes = ok && out ? std::string(reinterpret_cast<const char*>(out), size) : "";
  std::free(out);
  if (!ok) throw InputError("cannot encode as JPEG (" + std::string(err.message) + ")");
  return bytes;
}

bool starts_with(const std::string& bytes, const char* magic, std::size_t n) {
  return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
}

}  // namespace

cv::Mat read_image(const std::string& path, ImageMode mode) {
  const std::string bytes = read_bytes(path);
  if (starts_with(bytes, "\x89PNG\r\n\x1a\n", 8)) return decode_png(bytes, path, mode);
  if (starts_with(bytes, "\xff\xd8\xff", 3)) return decode_jpeg(bytes, path, mode);
  if (detail::looks_like_tiff(bytes))
    return detail::decode_tiff(bytes, path, mode, kMaxImageSidePx);
  throw InputError(path + ": cannot read as an image (expected PNG, JPEG or TIFF)");
}

cv::Mat read_color_image(const std::string& path) { return read_image(path, ImageMode::kColor); }

cv::Mat jpeg_roundtrip(const cv::Mat& bgr, int quality) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw InputError("JPEG compression: expected an 8-bit BGR image");
  }
  if (quality < 1 || quality > 100) {
    throw InputError("JPEG compression: quality " + std::to_string(quality) + " not in [1, 100]");
  }
  const cv::Mat image = bgr.isContinuous() ? bgr : bgr.clone();
  return decode_jpeg(encode_jpeg(image, quality), "compressed frame", ImageMode::kColor);
}

void write_image(const std::string& path, const cv::Mat& image, const std::string& ext) {
  if (ext != ".png")
    throw InputError(path + ": cannot encode an image as '" + ext + "' (use .png)");
  write_file(path, encode_png(image, path));
}

}  // namespace thicket::core
