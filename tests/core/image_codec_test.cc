// PNG, JPEG and TIFF files through libpng, libjpeg and libtiff (src/core/image_codec.cc): exact
// round trips, the modes of cv::imread on the real images of ../shared/data, refusals that name the
// file.
#include <gtest/gtest.h>
#include <tiffio.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"

namespace thicket::core {
namespace {

namespace fs = std::filesystem;

cv::Mat random_image(int rows, int cols, int type, unsigned seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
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

TEST(ImageCodec, PngRoundTripsAreExactForEveryWrittenType) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3}) {
    const cv::Mat m = random_image(37, 53, type, static_cast<unsigned>(type));
    const std::string p = (test::scratch_dir() / (std::to_string(type).append(".png"))).string();
    write_image(p, m);
    EXPECT_TRUE(same(read_image(p, ImageMode::kUnchanged), m)) << type;
  }
}

TEST(ImageCodec, ModesConvertAsImreadDoes) {
  const cv::Mat bgr = random_image(20, 30, CV_8UC3, 1), grey = random_image(20, 30, CV_8UC1, 2);
  const std::string pc = (test::scratch_dir() / "c.png").string();
  const std::string pg = (test::scratch_dir() / "g.png").string();
  write_image(pc, bgr);
  write_image(pg, grey);
  // Grey read as colour: three equal channels; colour read as grey: 0.299 R + 0.587 G + 0.114 B.
  cv::Mat expanded;
  cv::cvtColor(grey, expanded, cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(same(read_color_image(pg), expanded));
  cv::Mat weighted;
  cv::cvtColor(bgr, weighted, cv::COLOR_BGR2GRAY);
  const cv::Mat read_grey = read_image(pc, ImageMode::kGrey);
  ASSERT_EQ(read_grey.type(), CV_8UC1);
  EXPECT_LE(cv::norm(read_grey, weighted, cv::NORM_INF), 1.0);
  // 16 bits cut to 8 (the high byte) in colour and grey modes.
  const cv::Mat wide = random_image(10, 12, CV_16UC1, 3);
  const std::string pw = (test::scratch_dir() / "w.png").string();
  write_image(pw, wide);
  cv::Mat high;
  wide.convertTo(high, CV_8U, 1.0 / 256.0);
  const cv::Mat narrow = read_image(pw, ImageMode::kGrey);
  EXPECT_LE(cv::norm(narrow, high, cv::NORM_INF), 1.0);  // truncation against rounding
}

TEST(ImageCodec, RealImagesDecodeInEveryMode) {
  const fs::path data(THICKET_DATA_DIR);
  int seen = 0;
  for (const char* name : {"middlebury-cones/im0.png", "middlebury-cones/occlusion.png",
                           "sintel-alley1/frame_0002.png", "aerial-forest/OSBS_029.png",
                           "aerial-forest/2019_BLAN_3_751000_4330000_image_crop.jpg"}) {
    const fs::path p = data / name;
    if (!fs::exists(p)) continue;
    ++seen;
    const cv::Mat colour = read_color_image(p.string());
    const cv::Mat grey = read_image(p.string(), ImageMode::kGrey);
    const cv::Mat as_is = read_image(p.string(), ImageMode::kUnchanged);
    ASSERT_EQ(colour.type(), CV_8UC3) << name;
    ASSERT_EQ(grey.type(), CV_8UC1) << name;
    EXPECT_EQ(colour.size(), grey.size()) << name;
    EXPECT_EQ(as_is.size(), grey.size()) << name;
    cv::Mat weighted;
    cv::cvtColor(colour, weighted, cv::COLOR_BGR2GRAY);
    // The decoders' own grey (libpng's fixed point, libjpeg's luma) is the same picture.
    EXPECT_LT(cv::norm(grey, weighted, cv::NORM_L1) / static_cast<double>(grey.total()), 1.0)
        << name;
    double lo = 0, hi = 0;
    cv::minMaxLoc(grey, &lo, &hi);
    EXPECT_LT(lo, hi) << name << ": a flat image is no decoded photograph";
  }
  if (seen == 0) GTEST_SKIP() << "no external data at " << data;
}

TEST(ImageCodec, BadFilesAndImagesAreRefusedNamingTheFile) {
  const fs::path dir = test::scratch_dir();
  const std::string text = (dir / "text.png").string();
  std::ofstream(text) << "not an image";
  EXPECT_NE(error_of([&] { read_color_image(text); }).find(text + ": cannot read as an image"),
            std::string::npos);
  // A PNG cut short.
  const std::string whole = (dir / "whole.png").string(), cut = (dir / "cut.png").string();
  write_image(whole, random_image(40, 40, CV_8UC3, 4));
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(error_of([&] { read_color_image(cut); }).find(cut + ": cannot read as a PNG image"),
            std::string::npos);
  // A JPEG cut after its header.
  const std::string jpeg = (dir / "cut.jpg").string();
  std::ofstream(jpeg, std::ios::binary) << std::string("\xff\xd8\xff\xe0\x00\x10JFIF", 10);
  EXPECT_NE(error_of([&] { read_color_image(jpeg); }).find(jpeg + ": cannot read as a JPEG"),
            std::string::npos);
  // A whole JPEG cut in its scan, after the start-of-scan marker: libjpeg would fill the rest
  // with grey.
  const std::string whole_jpg =
      (fs::path(THICKET_SOURCE_DIR) / "fuzz" / "corpus" / "image" / "ok-3x2.jpg").string();
  const std::string cut_jpg = (dir / "cut_scan.jpg").string();
  std::ifstream jin(whole_jpg, std::ios::binary);
  const std::string jbytes((std::istreambuf_iterator<char>(jin)), {});
  const auto scan = jbytes.find("\xff\xda");
  ASSERT_NE(scan, std::string::npos);
  std::ofstream(cut_jpg, std::ios::binary) << jbytes.substr(0, scan + 20);
  EXPECT_NE(error_of([&] { read_color_image(cut_jpg); }).find("premature end of data segment"),
            std::string::npos)
      << error_of([&] { read_color_image(cut_jpg); });
  EXPECT_EQ(read_color_image(whole_jpg).size(), cv::Size(3, 2));
  // Without only its end marker (EOI): every row is there, and it reads as the whole file.
  const std::string no_eoi = (dir / "no_eoi.jpg").string();
  std::ofstream(no_eoi, std::ios::binary) << jbytes.substr(0, jbytes.size() - 2);
  EXPECT_TRUE(same(read_color_image(no_eoi), read_color_image(whole_jpg)));
  EXPECT_NE(error_of([&] { read_color_image((dir / "absent.png").string()); }).find("no such file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_color_image(dir.string()); }).find("is a folder"),
            std::string::npos);
  const std::string two = (dir / "two.png").string();
  EXPECT_NE(error_of([&] {
              write_image(two, cv::Mat(4, 4, CV_8UC2, cv::Scalar(1, 2)));
            }).find("cannot encode"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(two));
  EXPECT_NE(error_of([&] {
              write_image((dir / "x.bmp").string(), cv::Mat(4, 4, CV_8UC1), ".bmp");
            }).find("use .png"),
            std::string::npos);
}

// TIFF files (aerial tiles are GeoTIFFs), written with libtiff in the layouts tiles come in
// (strips or tiles, raw, LZW or deflate, with or without alpha).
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

TEST(TiffCodec, EveryLayoutReadsPixelForPixel) {
  const fs::path dir = test::scratch_dir();
  const cv::Mat bgr = random_image(37, 45, CV_8UC3, 5);
  const Layout layouts[] = {{COMPRESSION_NONE, false, false},
                            {COMPRESSION_LZW, false, false},
                            {COMPRESSION_ADOBE_DEFLATE, true, false},
                            {COMPRESSION_LZW, true, true}};
  int i = 0;
  for (const Layout& l : layouts) {
    std::string name = "t";  // appended: GCC 12 warns falsely on "t" + string here
    name += std::to_string(i++);
    name += ".tif";
    const std::string tif = (dir / name).string();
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
  write_tiff(whole, random_image(64, 64, CV_8UC3, 5), {});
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
