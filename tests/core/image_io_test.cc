#include "thicket/core/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"
#include "thicket/core/output.h"

namespace thicket::core {
namespace {

namespace fs = std::filesystem;

TEST(Pfm, RoundTripKeepsValuesAndRowOrder) {
  cv::Mat img(7, 5, CV_32FC1);
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 5; ++c) img.at<float>(r, c) = static_cast<float>(r * 10 + c) + 0.5f;
  img.at<float>(0, 0) = std::numeric_limits<float>::infinity();
  const auto path = (test::scratch_dir() / "rt.pfm").string();
  write_pfm(path, img);
  const cv::Mat back = read_pfm(path);
  ASSERT_EQ(back.size(), img.size());
  EXPECT_TRUE(std::isinf(back.at<float>(0, 0)));
  EXPECT_EQ(back.at<float>(6, 4), 64.5f);
  EXPECT_EQ(back.at<float>(1, 2), 12.5f);
}

TEST(Pfm, WritesTheLittleEndianGreyHeaderAndBottomRowFirst) {
  const cv::Mat img = (cv::Mat_<float>(2, 3) << 1, 2, 3, 4, 5, -6.5f);
  const auto path = (test::scratch_dir() / "header.pfm").string();
  write_pfm(path, img);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = "Pf\n3 2\n-1\n";
  ASSERT_EQ(bytes.size(), header.size() + 6 * 4);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  float first = 0;
  std::memcpy(&first, bytes.data() + header.size(), 4);
  EXPECT_EQ(first, 4.0f);  // the bottom row comes first
}

TEST(Pfm, ReadsMiddleburyGroundTruth) {
  const fs::path p = fs::path(THICKET_DATA_DIR) / "middlebury-motorcycle/disp0GT.pfm";
  if (!fs::exists(p)) GTEST_SKIP() << "no external data at " << p;
  const cv::Mat d = read_pfm(p.string());
  EXPECT_EQ(d.cols, 741);
  EXPECT_EQ(d.rows, 500);
  int finite = 0;
  double lo = 1e9, hi = -1e9;
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c)
      if (std::isfinite(d.at<float>(r, c))) {
        ++finite;
        lo = std::min(lo, static_cast<double>(d.at<float>(r, c)));
        hi = std::max(hi, static_cast<double>(d.at<float>(r, c)));
      }
  EXPECT_GT(finite, d.rows * d.cols / 2);
  EXPECT_GT(lo, 0);    // disparities are positive
  EXPECT_LT(hi, 300);  // and at most a few hundred pixels at quarter size
}

TEST(Pfm, BadFilesAreInputErrors) {
  const auto path = (test::scratch_dir() / "bad.pfm").string();
  std::ofstream(path) << "P6\n3 3\n255\n";
  EXPECT_THROW(read_pfm(path), InputError);
  EXPECT_THROW(read_pfm("/nonexistent/x.pfm"), InputError);
}

TEST(StagedOutput, NothingLandsUntilCommit) {
  const fs::path dir = test::scratch_dir() / "staged";
  fs::remove_all(dir);
  {
    StagedOutput out(dir);
    std::ofstream(out.stage("a.txt")) << "a";
    // Destroyed without commit: as after a failure.
  }
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  EXPECT_FALSE(fs::exists(dir));  // nor the folder it made
  {
    StagedOutput out(dir);
    std::ofstream(out.stage("a.txt")) << "a";
    std::ofstream(out.stage("b.txt")) << "b";
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "a.txt"));
  EXPECT_TRUE(fs::exists(dir / "b.txt"));
  StagedOutput out(dir);
  out.stage("never.txt");
  EXPECT_THROW(out.commit(), InputError);
}

}  // namespace
}  // namespace thicket::core
