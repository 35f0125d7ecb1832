// `thicket stereo`, `thicket stereo eval` and `thicket flow eval` end to end: outputs on a
// synthetic pair with a known answer, the real-data figures when ../shared/data is present,
// and exit 2 naming the file for bad input.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_run.h"
#include "thicket/core/flow_io.h"
#include "thicket/core/image_io.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::read_json;
using cli::run;

fs::path scratch(const std::string& name) {
  return cli::scratch_dir_in("thicket_stereo_flow_cli_test", name);
}

// A blurred random texture and its view from the right: every pixel `shift_px` to the left.
void write_pair(const fs::path& dir, int width, int height, int shift_px) {
  cv::Mat wide(height, width + shift_px, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(wide, wide, cv::Size(3, 3), 0.7);
  core::write_image((dir / "left.png").string(), wide.colRange(0, width));
  core::write_image((dir / "right.png").string(), wide.colRange(shift_px, shift_px + width));
}

std::string calib_text(int width, int height) {
  return "cam0=[500 0 80; 0 500 60; 0 0 1]\ncam1=[500 0 80; 0 500 60; 0 0 1]\ndoffs=0\n"
         "baseline=120\nwidth=" +
         std::to_string(width) + "\nheight=" + std::to_string(height) + "\nndisp=30\n";
}

TEST(StereoFlowCli, HelpExplainsEachCommand) {
  Outcome r = run("stereo --help");
  EXPECT_EQ(r.code, 0);
  for (const char* word : {"--left", "--right", "--calib", "disparity.pfm", "depth.pfm", "eval"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word << "\n" << r.output;
  }
  r = run("stereo eval --help");
  EXPECT_EQ(r.code, 0);
  for (const char* word : {"--disparity", "--gt", "bad_2_pct", "avg_err_px", "density"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word << "\n" << r.output;
  }
  r = run("flow eval --help");
  EXPECT_EQ(r.code, 0);
  for (const char* word : {"--prev", "--next", "--gt", "--invalid", "--method", "epe_px"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word << "\n" << r.output;
  }
}

TEST(StereoFlowCli, StereoAndEvalOnASyntheticPair) {
  const fs::path dir = scratch("synthetic");
  const int w = 160, h = 120, shift = 6;
  write_pair(dir, w, h, shift);
  std::ofstream(dir / "calib.txt") << calib_text(w, h);
  const fs::path out = dir / "out";
  Outcome r = run("stereo --left " + (dir / "left.png").string() + " --right " +
                  (dir / "right.png").string() + " --calib " + (dir / "calib.txt").string() +
                  " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "depth.png"));
  const cv::Mat d = core::read_pfm((out / "disparity.pfm").string());
  const cv::Mat z = core::read_pfm((out / "depth.pfm").string());
  ASSERT_EQ(d.size(), cv::Size(w, h));
  int right = 0;
  for (int y = 0; y < h; ++y)
    for (int x = shift; x < w; ++x) {
      const float v = d.at<float>(y, x);
      if (std::isfinite(v) && std::abs(v - shift) < 0.25f) {
        ++right;
        EXPECT_NEAR(z.at<float>(y, x), 0.12 * 500 / v, 1e-4);
      }
    }
  EXPECT_GT(right, 0.95 * (w - shift) * h);

  const cv::Mat gt(h, w, CV_32FC1, cv::Scalar(static_cast<float>(shift)));
  core::write_pfm((dir / "gt.pfm").string(), gt);
  r = run("stereo eval --disparity " + (out / "disparity.pfm").string() + " --gt " +
          (dir / "gt.pfm").string() + " --out " + (dir / "metrics.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = read_json(dir / "metrics.json");
  EXPECT_LT(j.at("bad_2_pct").get<double>(), 1.0);
  EXPECT_LT(j.at("avg_err_px").get<double>(), 0.2);
  EXPECT_GT(j.at("density").get<double>(), 0.95);
  EXPECT_LE(j.at("density").get<double>(), 1.0);
}

TEST(StereoFlowCli, FlowEvalOnASyntheticShift) {
  const fs::path dir = scratch("flow");
  cv::Mat wide(120, 166, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(wide, wide, cv::Size(0, 0), 2.0);
  // next(x - 3, y) = prev(x, y): the flow is (-3, 0).
  core::write_image((dir / "prev.png").string(), wide.colRange(0, 160));
  core::write_image((dir / "next.png").string(), wide.colRange(3, 163));
  core::write_flo((dir / "gt.flo").string(), cv::Mat(120, 160, CV_32FC2, cv::Scalar(-3.0f, 0.0f)));
  cv::Mat invalid(120, 160, CV_8UC1, cv::Scalar(0));
  invalid.colRange(0, 16).setTo(255);  // borders, where the flow is not defined
  invalid.colRange(144, 160).setTo(255);
  invalid.rowRange(0, 16).setTo(255);
  invalid.rowRange(104, 120).setTo(255);
  core::write_image((dir / "invalid.png").string(), invalid);
  for (const std::string method : {"farneback", "dis"}) {
    const fs::path metrics = dir / (method + ".json");
    const Outcome r =
        run("flow eval --prev " + (dir / "prev.png").string() + " --next " +
            (dir / "next.png").string() + " --gt " + (dir / "gt.flo").string() + " --invalid " +
            (dir / "invalid.png").string() + " --method " + method + " --out " + metrics.string());
    ASSERT_EQ(r.code, 0) << r.output;
    const auto j = read_json(metrics);
    EXPECT_LT(j.at("epe_px").get<double>(), 0.3) << method;
    EXPECT_GT(j.at("time_ms").get<double>(), 0.0) << method;
    EXPECT_EQ(j.at("valid_px").get<long long>(), 128 * 88) << method;
  }
}

TEST(StereoFlowCli, RealDataFigures) {
  const fs::path data(THICKET_DATA_DIR);
  const fs::path m = data / "middlebury-motorcycle", a = data / "sintel-alley1";
  if (!fs::exists(m) || !fs::exists(a)) {
    GTEST_SKIP() << "no external data at " << data << " (configure THICKET_DATA_DIR)";
  }
  const fs::path dir = scratch("real");
  Outcome r =
      run("stereo --left " + (m / "im0.png").string() + " --right " + (m / "im1.png").string() +
          " --calib " + (m / "calib.txt").string() + " --out " + (dir / "motorcycle").string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("stereo eval --disparity " + (dir / "motorcycle/disparity.pfm").string() + " --gt " +
          (m / "disp0GT.pfm").string() + " --out " + (dir / "stereo.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  auto j = read_json(dir / "stereo.json");
  EXPECT_LE(j.at("bad_2_pct").get<double>(), 5.7);  // the README's SGBM reference
  EXPECT_GE(j.at("density").get<double>(), 0.848);

  r = run("flow eval --prev " + (a / "frame_0002.png").string() + " --next " +
          (a / "frame_0003.png").string() + " --gt " + (a / "flow_0002_0003.flo").string() +
          " --invalid " + (a / "invalid_0002.png").string() + " --method farneback --out " +
          (dir / "flow.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  j = read_json(dir / "flow.json");
  EXPECT_NEAR(j.at("epe_px").get<double>(), 0.93, 0.05 * 0.93);
}

TEST(StereoFlowCli, BadInputExitsTwoNamingTheFileAndWritesNothing) {
  const fs::path dir = scratch("bad");
  const int w = 64, h = 48;
  write_pair(dir, w, h, 4);
  std::ofstream(dir / "calib.txt") << calib_text(w, h);
  std::ofstream(dir / "wrong_size.txt") << calib_text(w + 1, h);
  std::ofstream(dir / "broken.txt") << "cam0=[500 0 80; 0 500 60]\n";
  const std::string L = (dir / "left.png").string(), R = (dir / "right.png").string();
  const fs::path out = dir / "out";
  auto expect_rejected = [&](const std::string& args, const std::string& named) {
    const Outcome r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out / "disparity.pfm")) << args;
    EXPECT_FALSE(fs::exists(out / "metrics.json")) << args;
  };
  const std::string missing = (dir / "missing.png").string();
  const std::string calib = " --calib " + (dir / "calib.txt").string() + " --out " + out.string();
  expect_rejected("stereo --left " + missing + " --right " + R + calib, missing);
  expect_rejected("stereo --left " + L + " --right " + missing + calib, missing);
  expect_rejected("stereo --left " + L + " --right " + R + " --calib " +
                      (dir / "nope.txt").string() + " --out " + out.string(),
                  (dir / "nope.txt").string());
  expect_rejected("stereo --left " + L + " --right " + R + " --calib " +
                      (dir / "broken.txt").string() + " --out " + out.string(),
                  (dir / "broken.txt").string() + ":1: cam0");
  expect_rejected("stereo --left " + L + " --right " + R + " --calib " +
                      (dir / "wrong_size.txt").string() + " --out " + out.string(),
                  (dir / "wrong_size.txt").string());
  expect_rejected("stereo --left " + L + " --out " + out.string(), "--right");

  const std::string missing_pfm = (dir / "missing.pfm").string();
  cv::Mat gt(h, w, CV_32FC1, cv::Scalar(4.0f));
  core::write_pfm((dir / "gt.pfm").string(), gt);
  expect_rejected("stereo eval --disparity " + missing_pfm + " --gt " + (dir / "gt.pfm").string() +
                      " --out " + (out / "metrics.json").string(),
                  missing_pfm);
  {
    std::ofstream truncated(dir / "truncated.pfm", std::ios::binary);
    truncated << "Pf\n" << w << " " << h << "\n-1\n" << std::string(100, '\0');
  }
  expect_rejected("stereo eval --disparity " + (dir / "truncated.pfm").string() + " --gt " +
                      (dir / "gt.pfm").string() + " --out " + (out / "metrics.json").string(),
                  (dir / "truncated.pfm").string() + ": truncated");

  const std::string flow_args = "flow eval --prev " + L + " --next " + R + " --out " +
                                (out / "metrics.json").string() + " --gt ";
  expect_rejected(flow_args + (dir / "missing.flo").string(), (dir / "missing.flo").string());
  {
    std::ofstream truncated(dir / "truncated.flo", std::ios::binary);
    const float tag = 202021.25f;
    const std::int32_t fw = w, fh = h;
    truncated.write(reinterpret_cast<const char*>(&tag), 4);
    truncated.write(reinterpret_cast<const char*>(&fw), 4);
    truncated.write(reinterpret_cast<const char*>(&fh), 4);
    truncated << std::string(64, '\0');
  }
  expect_rejected(flow_args + (dir / "truncated.flo").string(),
                  (dir / "truncated.flo").string() + ": truncated");
  core::write_flo((dir / "gt.flo").string(), cv::Mat(h, w, CV_32FC2, cv::Scalar(0, 0)));
  expect_rejected(flow_args + (dir / "gt.flo").string() + " --method lk", "--method lk");
  expect_rejected(flow_args + (dir / "gt.flo").string() + " --invalid " + missing, missing);
  core::write_flo((dir / "small.flo").string(), cv::Mat(h - 1, w, CV_32FC2, cv::Scalar(0, 0)));
  expect_rejected(flow_args + (dir / "small.flo").string(), (dir / "small.flo").string());
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
