// .flo reading and writing, and rejection of damaged .flo and PFM files.
#include "thicket/core/flow_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"

namespace thicket::core {
namespace {

namespace fs = std::filesystem;

fs::path scratch_file(const std::string& name) { return test::scratch_dir() / name; }

cv::Mat ramp_flow(int w, int h) {
  cv::Mat f(h, w, CV_32FC2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.at<cv::Vec2f>(y, x) = {0.25f * x - 1.0f, -0.5f * y + 0.125f};
  return f;
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Expects read(path) to throw InputError whose message names the file and contains `what`.
template <typename Read>
void expect_rejected(Read read, const fs::path& p, const std::string& what) {
  try {
    read(p.string());
    ADD_FAILURE() << p << ": accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Flo, RoundTripKeepsValuesAndLayout) {
  const cv::Mat f = ramp_flow(7, 5);
  const fs::path p = scratch_file("rt.flo");
  write_flo(p.string(), f);
  EXPECT_EQ(fs::file_size(p), 12u + 7u * 5u * 8u);
  // The header as the format defines it.
  const std::string bytes = file_bytes(p);
  float tag;
  std::int32_t w, h;
  std::memcpy(&tag, bytes.data(), 4);
  std::memcpy(&w, bytes.data() + 4, 4);
  std::memcpy(&h, bytes.data() + 8, 4);
  EXPECT_EQ(tag, 202021.25f);
  EXPECT_EQ(w, 7);
  EXPECT_EQ(h, 5);
  // Row by row from the top, u then v: the first pair is pixel (0, 0), the second (1, 0).
  float u1;
  std::memcpy(&u1, bytes.data() + 12 + 8, 4);
  EXPECT_EQ(u1, -0.75f);

  const cv::Mat back = read_flo(p.string());
  ASSERT_EQ(back.type(), CV_32FC2);
  ASSERT_EQ(back.size(), f.size());
  EXPECT_EQ(cv::norm(back, f, cv::NORM_INF), 0.0);
}

TEST(Flo, ReadsSintelGroundTruth) {
  const fs::path p = fs::path(THICKET_DATA_DIR) / "sintel-alley1/flow_0002_0003.flo";
  if (!fs::exists(p)) GTEST_SKIP() << "no external data at " << p << " (set THICKET_DATA_DIR)";
  const cv::Mat f = read_flo(p.string());
  EXPECT_EQ(f.cols, 1024);
  EXPECT_EQ(f.rows, 436);
  double sum = 0;
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) {
      const auto v = f.at<cv::Vec2f>(y, x);
      ASSERT_TRUE(std::isfinite(v[0]) && std::isfinite(v[1]));
      sum += std::hypot(v[0], v[1]);
    }
  // The README's zero-flow end-point error (over valid pixels) is 2.98 px; over all pixels the
  // mean flow magnitude is of that order, not zero and not hundreds.
  const double mean = sum / (f.rows * f.cols);
  EXPECT_GT(mean, 1.0);
  EXPECT_LT(mean, 10.0);
}

TEST(Flo, RejectsMissingTruncatedAndBadFiles) {
  const fs::path good = scratch_file("good.flo");
  write_flo(good.string(), ramp_flow(6, 4));
  const std::string bytes = file_bytes(good);
  auto read = [](const std::string& p) { return read_flo(p); };

  expect_rejected(read, scratch_file("missing.flo"), "cannot open");

  const fs::path shorter = scratch_file("truncated.flo");
  put_bytes(shorter, bytes.substr(0, bytes.size() - 3));
  expect_rejected(read, shorter, "truncated");

  const fs::path header_only = scratch_file("header.flo");
  put_bytes(header_only, bytes.substr(0, 7));
  expect_rejected(read, header_only, "truncated");

  const fs::path empty = scratch_file("empty.flo");
  put_bytes(empty, "");
  expect_rejected(read, empty, "truncated");

  std::string tagged = bytes;
  const float wrong_tag = 202021.0f;
  std::memcpy(tagged.data(), &wrong_tag, 4);
  const fs::path bad_tag = scratch_file("tag.flo");
  put_bytes(bad_tag, tagged);
  expect_rejected(read, bad_tag, "tag");

  for (const std::int32_t w : {0, -5, 2000000000}) {
    std::string sized = bytes;
    std::memcpy(sized.data() + 4, &w, 4);
    const fs::path absurd = scratch_file("size.flo");
    put_bytes(absurd, sized);
    expect_rejected(read, absurd, "not plausible");
  }
  // Both sides plausible alone, but 4e10 pixels together.
  std::string huge = bytes;
  const std::int32_t side = 99999;
  std::memcpy(huge.data() + 4, &side, 4);
  std::memcpy(huge.data() + 8, &side, 4);
  const fs::path too_many = scratch_file("huge.flo");
  put_bytes(too_many, huge);
  expect_rejected(read, too_many, "not plausible");

  const fs::path longer = scratch_file("trailing.flo");
  put_bytes(longer, bytes + "xxxxxxxx");
  expect_rejected(read, longer, "bytes after");

  EXPECT_THROW(write_flo(scratch_file("one_channel.flo").string(), cv::Mat(3, 3, CV_32FC1)),
               InputError);
}

TEST(Pfm, RejectsTruncatedFiles) {
  cv::Mat img(4, 6, CV_32FC1, cv::Scalar(1.5f));
  const fs::path good = scratch_file("good.pfm");
  write_pfm(good.string(), img);
  const std::string bytes = file_bytes(good);
  auto read = [](const std::string& p) { return read_pfm(p); };

  const fs::path data_cut = scratch_file("data_cut.pfm");
  put_bytes(data_cut, bytes.substr(0, bytes.size() - 1));
  expect_rejected(read, data_cut, "truncated");

  const fs::path one_row = scratch_file("one_row.pfm");
  put_bytes(one_row, bytes.substr(0, bytes.size() - 3 * 6 * 4));
  expect_rejected(read, one_row, "truncated");

  const fs::path header_cut = scratch_file("header_cut.pfm");
  put_bytes(header_cut, "Pf\n6 4\n");
  expect_rejected(read, header_cut, "no scale line");

  const fs::path no_data = scratch_file("no_data.pfm");
  put_bytes(no_data, "Pf\n6 4\n-1\n");
  expect_rejected(read, no_data, "truncated");

  // A header that claims far more data than the file holds must fail as an input error, not
  // by trying to allocate it.
  const fs::path absurd = scratch_file("absurd.pfm");
  put_bytes(absurd, "Pf\n30000 30000\n-1\n" + std::string(64, '\0'));
  expect_rejected(read, absurd, "truncated");
  const fs::path too_wide = scratch_file("too_wide.pfm");
  put_bytes(too_wide, "Pf\n2000000000 2000000000\n-1\n" + std::string(64, '\0'));
  expect_rejected(read, too_wide, "each in [1, 32768] px");
}

}  // namespace
}  // namespace thicket::core
