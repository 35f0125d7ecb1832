// TIFF files (aerial tiles are GeoTIFFs): written here with libtiff in the layouts tiles come
// in (strips or tiles, raw, LZW or deflate, with or without alpha), read back pixel for pixel.
#include <gtest/gtest.h>
#include <tiffio.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"

namespace thicket::core {
namespace {

namespace fs = std::filesystem;

struct Layout {
  std::uint16_t compression = COMPRESSION_NONE;
  bool tiled = false;
  bool alpha = false;
};

// `bgr` (CV_8UC3) as an RGB TIFF, with an opaque alpha channel when asked.
void write_tiff(const std::string& path, const cv::Mat& bgr, const Layout& l) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(t, nullptr);
  const std::uint16_t spp = l.alpha ? 4 : 3;
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(bgr.cols));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(bgr.rows));
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, spp);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_RGB);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(t, TIFFTAG_COMPRESSION, l.compression);
  if (l.alpha) {
    const std::uint16_t extra[] = {EXTRASAMPLE_UNASSALPHA};
    TIFFSetField(t, TIFFTAG_EXTRASAMPLES, 1, extra);
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, l.alpha ? cv::COLOR_BGR2RGBA : cv::COLOR_BGR2RGB);
  if (l.alpha) {
    std::vector<cv::Mat> ch;
    cv::split(rgb, ch);
    ch[3].setTo(255);
    cv::merge(ch, rgb);
  }
  if (l.tiled) {
    const std::uint32_t side = 16;
    TIFFSetField(t, TIFFTAG_TILEWIDTH, side);
    TIFFSetField(t, TIFFTAG_TILELENGTH, side);
    std::vector<uchar> tile(side * side * spp);
    for (int y = 0; y < rgb.rows; y += side) {
      for (int x = 0; x < rgb.cols; x += side) {
        std::fill(tile.begin(), tile.end(), 0);
        for (int r = 0; r < static_cast<int>(side) && y + r < rgb.rows; ++r) {
          const int n = std::min(static_cast<int>(side), rgb.cols - x) * spp;
          std::copy_n(rgb.ptr<uchar>(y + r) + x * spp, n, tile.data() + r * side * spp);
        }
        ASSERT_GE(TIFFWriteTile(t, tile.data(), x, y, 0, 0), 0);
      }
    }
  } else {
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 7);
    for (int r = 0; r < rgb.rows; ++r) ASSERT_EQ(TIFFWriteScanline(t, rgb.ptr(r), r, 0), 1);
  }
  TIFFClose(t);
}

cv::Mat random_bgr(int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC3);
  cv::RNG(5).fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TiffCodec, EveryLayoutReadsPixelForPixel) {
  const fs::path dir = test::scratch_dir();
  const cv::Mat bgr = random_bgr(37, 45);
  const Layout layouts[] = {{COMPRESSION_NONE, false, false},
                            {COMPRESSION_LZW, false, false},
                            {COMPRESSION_ADOBE_DEFLATE, true, false},
                            {COMPRESSION_LZW, true, true}};
  int i = 0;
  for (const Layout& l : layouts) {
    const std::string tif = (dir / ("t" + std::to_string(i++) + ".tif")).string();
    write_tiff(tif, bgr, l);
    EXPECT_TRUE(same(read_image(tif, ImageMode::kColor), bgr)) << tif;
    // Grey as OpenCV converts colour (the PNG reader's libpng weights round differently).
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    EXPECT_TRUE(same(read_image(tif, ImageMode::kGrey), grey)) << tif;
    const cv::Mat unchanged = read_image(tif, ImageMode::kUnchanged);
    ASSERT_EQ(unchanged.channels(), l.alpha ? 4 : 3) << tif;
    if (l.alpha) {
      std::vector<cv::Mat> ch;
      cv::split(unchanged, ch);
      EXPECT_EQ(cv::countNonZero(ch[3] != 255), 0) << tif;
    }
  }
}

TEST(TiffCodec, BadTiffsAreRefusedNamingTheFile) {
  const fs::path dir = test::scratch_dir();
  const std::string whole = (dir / "whole.tif").string(), cut = (dir / "cut.tif").string();
  write_tiff(whole, random_bgr(64, 64), {});
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  // The header alone: its first directory is missing.
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, 8);
  EXPECT_NE(error_of([&] { read_color_image(cut); }).find(cut + ": cannot read as TIFF"),
            std::string::npos);
  // A side beyond the readers' bound.
  const std::string wide = (dir / "wide.tif").string();
  TIFF* t = TIFFOpen(wide.c_str(), "w");
  ASSERT_NE(t, nullptr);
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, 40000u);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, 1u);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  std::vector<uchar> row(40000, 7);
  TIFFWriteScanline(t, row.data(), 0, 0);
  TIFFClose(t);
  EXPECT_NE(error_of([&] { read_color_image(wide); }).find("each side must be in [1, 32768]"),
            std::string::npos);
}

}  // namespace
}  // namespace thicket::core
