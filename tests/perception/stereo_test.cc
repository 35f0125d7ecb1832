// Stereo (calibration, SGBM, depth, Middlebury measures) and flow end-point error: analytic
// cases, a synthetic shifted texture, and the real Middlebury and Sintel data when present.
#include "thicket/perception/stereo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <vector>

#include "../support/scratch_dir.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/flow_io.h"
#include "thicket/core/image_io.h"
#include "thicket/perception/flow_metrics.h"
#include "thicket/perception/optical_flow.h"

namespace thicket::perception {
namespace {

namespace fs = std::filesystem;
constexpr float kInf = std::numeric_limits<float>::infinity();

fs::path write_calib(const std::string& name, const std::string& text) {
  const fs::path p = test::scratch_dir() / name;
  std::ofstream(p) << text;
  return p;
}

const std::string kMotorcycleCalib =
    "cam0=[994.978 0 311.193; 0 994.978 254.877; 0 0 1]\n"
    "cam1=[994.978 0 342.279; 0 994.978 254.877; 0 0 1]\n"
    "doffs=31.086\n"
    "baseline=193.001\n"
    "width=741\n"
    "height=500\n"
    "ndisp=70\n";

// Expects read_middlebury_calib to throw an InputError whose message contains each of `parts`.
void expect_calib_error(const std::string& text, const std::vector<std::string>& parts) {
  const fs::path p = write_calib("bad_calib.txt", text);
  try {
    read_middlebury_calib(p.string());
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const core::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

std::string replace_line(const std::string& text, const std::string& key, const std::string& line) {
  std::string out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (l.rfind(key + "=", 0) == 0) {
      if (!line.empty()) out += line + "\n";
    } else {
      out += l + "\n";
    }
  }
  return out;
}

TEST(MiddleburyCalib, ReadsEveryFieldWithBaselineInMetres) {
  const auto c = read_middlebury_calib(write_calib("good.txt", kMotorcycleCalib).string());
  EXPECT_DOUBLE_EQ(c.f_px, 994.978);
  EXPECT_DOUBLE_EQ(c.cx_px, 311.193);
  EXPECT_DOUBLE_EQ(c.cy_px, 254.877);
  EXPECT_DOUBLE_EQ(c.doffs_px, 31.086);
  EXPECT_DOUBLE_EQ(c.baseline_m, 0.193001);
  EXPECT_EQ(c.width_px, 741);
  EXPECT_EQ(c.height_px, 500);
  EXPECT_EQ(c.ndisp, 70);
  StereoOptions o;
  EXPECT_EQ(disparity_range(o, &c), 80);  // 70 rounded up to a multiple of 16
  EXPECT_EQ(disparity_range(o, nullptr), 64);
  o.num_disparities = 32;
  EXPECT_EQ(disparity_range(o, &c), 32);
}

TEST(MiddleburyCalib, BaselineUnitsAndOptionalNdisp) {
  std::string text = replace_line(kMotorcycleCalib, "baseline", "baseline=0.25 m");
  text = replace_line(text, "ndisp", "");
  const auto c = read_middlebury_calib(write_calib("metres.txt", text).string());
  EXPECT_DOUBLE_EQ(c.baseline_m, 0.25);
  EXPECT_EQ(c.ndisp, 0);
  text = replace_line(kMotorcycleCalib, "baseline", "baseline=120 mm");
  EXPECT_DOUBLE_EQ(read_middlebury_calib(write_calib("mm.txt", text).string()).baseline_m, 0.12);
}

TEST(MiddleburyCalib, EachErrorNamesFileAndLineOrKey) {
  try {
    read_middlebury_calib("/nonexistent/calib.txt");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/calib.txt"), std::string::npos);
  }
  for (const std::string key : {"cam0", "doffs", "baseline", "width", "height"}) {
    expect_calib_error(replace_line(kMotorcycleCalib, key, ""), {"missing key " + key});
  }
  expect_calib_error(kMotorcycleCalib + "this line has no equals sign\n",
                     {":8:", "expected key=value"});
  expect_calib_error(
      replace_line(kMotorcycleCalib, "cam0", "cam0=[994.978 0 311.193; 0 994.978 254.877; 0 0]"),
      {":1: cam0", "9 numbers"});
  expect_calib_error(replace_line(kMotorcycleCalib, "cam0", "cam0=994.978"), {":1: cam0"});
  expect_calib_error(replace_line(kMotorcycleCalib, "cam0", "cam0=[0 0 1; 0 0 1; 0 0 1]"),
                     {":1: cam0", "positive"});
  // replace_line keeps a replaced line in its place: doffs stays line 3.
  expect_calib_error(replace_line(kMotorcycleCalib, "doffs", "doffs=thirty"),
                     {":3: doffs", "expected a number"});
  expect_calib_error(replace_line(kMotorcycleCalib, "baseline", "baseline=193 ft"),
                     {":4: baseline", "unit 'ft'"});
  expect_calib_error(replace_line(kMotorcycleCalib, "baseline", "baseline=-193"),
                     {":4: baseline", "positive"});
  expect_calib_error(replace_line(kMotorcycleCalib, "width", "width=741.5"),
                     {":5: width", "integer"});
  expect_calib_error(replace_line(kMotorcycleCalib, "height", "height=0"),
                     {":6: height", "positive"});
  expect_calib_error(replace_line(kMotorcycleCalib, "ndisp", "ndisp=seventy"),
                     {":7: ndisp", "expected a number"});
}

TEST(DisparityToDepth, FollowsTheMiddleburyFormula) {
  cv::Mat d = (cv::Mat_<float>(1, 5) << 10.0f, 50.5f, kInf, -31.086f, -40.0f);
  const double f = 994.978, b = 0.193001, doffs = 31.086;
  const cv::Mat z = disparity_to_depth(d, f, b, doffs);
  ASSERT_EQ(z.type(), CV_32FC1);
  EXPECT_NEAR(z.at<float>(0, 0), b * f / (10.0 + doffs), 1e-5);
  EXPECT_NEAR(z.at<float>(0, 1), b * f / (50.5 + doffs), 1e-5);
  EXPECT_TRUE(std::isinf(z.at<float>(0, 2)));  // unknown disparity
  EXPECT_TRUE(std::isinf(z.at<float>(0, 3)));  // d + doffs = 0
  EXPECT_TRUE(std::isinf(z.at<float>(0, 4)));  // behind the camera
  EXPECT_THROW(disparity_to_depth(cv::Mat(2, 2, CV_16S), f, b, doffs), core::InputError);
  const cv::Mat unknown = disparity_to_depth(d, f, b, doffs, NoMatch::kNaN);
  EXPECT_EQ(unknown.at<float>(0, 0), z.at<float>(0, 0));
  EXPECT_EQ(unknown.at<float>(0, 1), z.at<float>(0, 1));
  for (int x = 2; x < 5; ++x) EXPECT_TRUE(std::isnan(unknown.at<float>(0, x))) << x;
}

TEST(EvaluateDisparity, HandMadeExample) {
  // Ground truth known on 5 of 6 pixels; the estimate misses one of those 5.
  const cv::Mat gt = (cv::Mat_<float>(2, 3) << 10, 20, 30, 40, 50, kInf);
  const cv::Mat est = (cv::Mat_<float>(2, 3) << 10.5f, 23, kInf, 40, 47.5f, 7);
  const StereoMetrics m = evaluate_disparity(est, gt);
  EXPECT_EQ(m.gt_px, 5);
  EXPECT_EQ(m.evaluated_px, 4);
  EXPECT_DOUBLE_EQ(m.density, 0.8);
  EXPECT_DOUBLE_EQ(m.bad_2_pct, 50.0);  // errors 0.5, 3, 0, 2.5: two above 2 px
  EXPECT_DOUBLE_EQ(m.avg_err_px, 1.5);
  // Exactly 2 px off is not bad.
  const cv::Mat two = (cv::Mat_<float>(1, 2) << 12, 10);
  const cv::Mat truth = (cv::Mat_<float>(1, 2) << 10, 10);
  EXPECT_DOUBLE_EQ(evaluate_disparity(two, truth).bad_2_pct, 0.0);
  EXPECT_THROW(evaluate_disparity(est, cv::Mat(3, 2, CV_32F, cv::Scalar(1))), core::InputError);
}

// A random texture, blurred a little so that it has sub-pixel structure, and its copy seen
// from a camera to the right, every pixel moved left by `shift_px`: right(x - shift_px) =
// left(x), the disparity is shift_px everywhere.
std::pair<cv::Mat, cv::Mat> shifted_pair(int width, int height, int shift_px, bool colour) {
  cv::Mat wide(height, width + shift_px, colour ? CV_8UC3 : CV_8UC1);
  cv::RNG rng(7);
  rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(wide, wide, cv::Size(3, 3), 0.7);
  cv::Mat left = wide.colRange(0, width).clone();
  cv::Mat right = wide.colRange(shift_px, shift_px + width).clone();
  return {left, right};
}

TEST(ComputeDisparity, RecoversTheShiftOfASyntheticTexture) {
  for (const bool colour : {false, true}) {
    const int shift = 9;
    const auto [left, right] = shifted_pair(160, 120, shift, colour);
    StereoOptions o;
    o.num_disparities = 32;
    const cv::Mat d = compute_disparity(left, right, o);
    ASSERT_EQ(d.type(), CV_32FC1);
    ASSERT_EQ(d.size(), left.size());
    int inner = 0, inner_right = 0, margin = 0, margin_right = 0;
    for (int y = 0; y < d.rows; ++y) {
      for (int x = shift; x < d.cols; ++x) {  // pixels whose match is inside the right image
        const float v = d.at<float>(y, x);
        const bool ok = std::isfinite(v) && std::abs(v - shift) < 0.25f;
        if (x >= o.num_disparities) {
          ++inner;
          inner_right += ok;
        } else {
          ++margin;
          margin_right += ok;
        }
      }
    }
    EXPECT_GT(inner_right, 0.97 * inner) << "colour " << colour;
    // The left margin that OpenCV leaves empty gets disparities through the padding.
    EXPECT_GT(margin_right, 0.9 * margin) << "colour " << colour;
    o.pad_left = false;
    const cv::Mat unpadded = compute_disparity(left, right, o);
    EXPECT_EQ(cv::countNonZero(unpadded.colRange(shift, o.num_disparities) < 1e30f), 0);
  }
}

TEST(ComputeDisparity, RejectsBadInput) {
  const auto [left, right] = shifted_pair(64, 48, 4, false);
  StereoOptions o;
  EXPECT_THROW(compute_disparity(cv::Mat(), right, o), core::InputError);
  EXPECT_THROW(compute_disparity(left, right.colRange(0, 60).clone(), o), core::InputError);
  cv::Mat colour;
  cv::cvtColor(right, colour, cv::COLOR_GRAY2BGR);
  EXPECT_THROW(compute_disparity(left, colour, o), core::InputError);
  o.num_disparities = 20;
  EXPECT_THROW(compute_disparity(left, right, o), core::InputError);
  o.num_disparities = 16;
  o.block_size_px = 4;
  EXPECT_THROW(compute_disparity(left, right, o), core::InputError);
  // A search range that leaves no column to match (OpenCV aborted on it), padded or not; one
  // that leaves a column still runs.
  o.block_size_px = 5;
  for (const bool pad : {true, false}) {
    o.pad_left = pad;
    o.min_disparity_px = -(64 + (pad ? 16 : 0));
    EXPECT_THROW(compute_disparity(left, right, o), core::InputError) << pad;
    o.min_disparity_px += 1;
    EXPECT_EQ(compute_disparity(left, right, o).size(), left.size()) << pad;
  }
}

TEST(StereoOptions, ConfigRulesAreChecked) {
  StereoOptions o;
  core::ConfigSchema schema;
  describe(schema, "stereo", o);
  schema.validate();
  schema.set("stereo.num_disparities=40");
  EXPECT_THROW(schema.validate(), core::ConfigError);
  schema.set("stereo.num_disparities=48");
  schema.set("stereo.p2=4");
  EXPECT_THROW(schema.validate(), core::ConfigError);
  schema.set("stereo.p2=32");
  EXPECT_THROW(schema.set("stereo.mode=fast"), core::ConfigError);
  schema.validate();
  EXPECT_EQ(o.num_disparities, 48);
}

// Real data ----------------------------------------------------------------------------------

fs::path data_dir(const std::string& name) { return fs::path(THICKET_DATA_DIR) / name; }

#define SKIP_WITHOUT(dir)                                                                 \
  if (!fs::exists(dir)) {                                                                 \
    GTEST_SKIP() << "no external data at " << (dir) << " (configure THICKET_DATA_DIR to " \
                 << "../shared/data)";                                                    \
  }

StereoMetrics run_middlebury(const fs::path& dir, const StereoOptions& base, bool imread_grey,
                             cv::Mat* disparity = nullptr) {
  const auto calib = read_middlebury_calib((dir / "calib.txt").string());
  const auto flag = imread_grey ? core::ImageMode::kGrey : core::ImageMode::kColor;
  const cv::Mat left = core::read_image((dir / "im0.png").string(), flag);
  const cv::Mat right = core::read_image((dir / "im1.png").string(), flag);
  StereoOptions o = base;
  o.num_disparities = disparity_range(base, &calib);
  const cv::Mat d = compute_disparity(left, right, o);
  if (disparity) *disparity = d;
  return evaluate_disparity(d, core::read_pfm((dir / "disp0GT.pfm").string()));
}

// OpenCV's plain StereoSGBM with the parameters the data README gives for its references.
StereoOptions reference_options() {
  StereoOptions o;
  o.mode = SgmMode::kSgbm;
  o.uniqueness_pct = 10;
  o.pad_left = false;
  return o;
}

TEST(StereoRealData, ReferenceParametersReproduceTheReadmeFigures) {
  // This pins the definition of the measures: the README's figures come out only when zero
  // disparity counts as unknown and bad pixels are counted among the estimated ones.
  const fs::path m = data_dir("middlebury-motorcycle"), c = data_dir("middlebury-cones");
  SKIP_WITHOUT(m);
  SKIP_WITHOUT(c);
  const StereoMetrics mm = run_middlebury(m, reference_options(), true);
  EXPECT_NEAR(100.0 * mm.density, 84.8, 0.05);
  EXPECT_NEAR(mm.bad_2_pct, 5.7, 0.05);
  EXPECT_NEAR(mm.avg_err_px, 1.03, 0.005);
  const StereoMetrics cm = run_middlebury(c, reference_options(), true);
  EXPECT_NEAR(100.0 * cm.density, 82.2, 0.05);
  EXPECT_NEAR(cm.bad_2_pct, 4.33, 0.005);
  EXPECT_NEAR(cm.avg_err_px, 0.54, 0.005);
}

TEST(StereoRealData, DefaultsBeatTheSgbmReferenceOnMotorcycleAndCones) {
  const fs::path m = data_dir("middlebury-motorcycle"), c = data_dir("middlebury-cones");
  SKIP_WITHOUT(m);
  SKIP_WITHOUT(c);
  cv::Mat disparity;
  const StereoMetrics mm = run_middlebury(m, StereoOptions{}, false, &disparity);
  EXPECT_GE(mm.density, 0.848);
  EXPECT_LE(mm.bad_2_pct, 5.7);
  EXPECT_LE(mm.avg_err_px, 1.03);
  const StereoMetrics cm = run_middlebury(c, StereoOptions{}, false);
  EXPECT_GE(cm.density, 0.822);
  EXPECT_LE(cm.bad_2_pct, 4.33);

  // Depth through the calibration: the README's reference has 1.5 % mean relative error.
  const auto calib = read_middlebury_calib((m / "calib.txt").string());
  const cv::Mat z = disparity_to_depth(disparity, calib.f_px, calib.baseline_m, calib.doffs_px);
  const cv::Mat z_gt = disparity_to_depth(core::read_pfm((m / "disp0GT.pfm").string()), calib.f_px,
                                          calib.baseline_m, calib.doffs_px);
  double sum = 0;
  long n = 0;
  for (int y = 0; y < z.rows; ++y)
    for (int x = 0; x < z.cols; ++x) {
      const float a = z.at<float>(y, x), b = z_gt.at<float>(y, x);
      if (std::isfinite(a) && std::isfinite(b)) {
        sum += std::abs(a - b) / b;
        ++n;
      }
    }
  ASSERT_GT(n, 0);
  EXPECT_LT(sum / n, 0.015);
}

// Flow end-point error -----------------------------------------------------------------------

TEST(EndPointError, KnownOffsetsMasksAndUnknownTruth) {
  cv::Mat gt(4, 5, CV_32FC2, cv::Scalar(1.0f, -2.0f));
  cv::Mat flow = gt + cv::Scalar(3.0f, 4.0f);  // 5 px off everywhere
  FlowErrorStats s = end_point_error(flow, gt);
  EXPECT_EQ(s.valid_px, 20);
  EXPECT_NEAR(s.epe_px, 5.0, 1e-9);
  // One pixel far off, then masked out; one with Middlebury's "unknown" truth.
  flow.at<cv::Vec2f>(1, 1) = {101.0f, -2.0f};
  s = end_point_error(flow, gt);
  EXPECT_NEAR(s.epe_px, (19 * 5.0 + 100.0) / 20, 1e-9);
  cv::Mat invalid(4, 5, CV_8UC1, cv::Scalar(0));
  invalid.at<uchar>(1, 1) = 255;
  gt.at<cv::Vec2f>(3, 4) = {1e10f, 1e10f};
  s = end_point_error(flow, gt, invalid);
  EXPECT_EQ(s.valid_px, 18);
  EXPECT_NEAR(s.epe_px, 5.0, 1e-9);
  EXPECT_THROW(end_point_error(flow, gt, cv::Mat(2, 2, CV_8UC1)), core::InputError);
  EXPECT_THROW(end_point_error(flow.rowRange(0, 2), gt), core::InputError);
  EXPECT_THROW(end_point_error(cv::Mat(4, 5, CV_32FC1), gt), core::InputError);
}

FlowErrorStats run_sintel(const fs::path& dir, const std::string& method) {
  const cv::Mat a = core::read_image((dir / "frame_0002.png").string(), core::ImageMode::kGrey);
  const cv::Mat b = core::read_image((dir / "frame_0003.png").string(), core::ImageMode::kGrey);
  const cv::Mat invalid =
      core::read_image((dir / "invalid_0002.png").string(), core::ImageMode::kGrey);
  FlowOptions o;
  o.method = core::enum_from_name<FlowMethod>(method, "method");
  return end_point_error(compute_flow(a, b, o),
                         core::read_flo((dir / "flow_0002_0003.flo").string()), invalid);
}

TEST(FlowRealData, SintelAlley1MatchesTheReadmeReferences) {
  const fs::path dir = data_dir("sintel-alley1");
  SKIP_WITHOUT(dir);
  const FlowErrorStats farneback = run_sintel(dir, "farneback");
  EXPECT_NEAR(farneback.epe_px, 0.93, 0.05 * 0.93);
  const FlowErrorStats dis = run_sintel(dir, "dis");
  EXPECT_NEAR(dis.epe_px, 0.34, 0.05 * 0.34);
  // Zero flow, the README's 2.98 px, checks the reader and the mask together.
  const cv::Mat gt = core::read_flo((dir / "flow_0002_0003.flo").string());
  const cv::Mat invalid =
      core::read_image((dir / "invalid_0002.png").string(), core::ImageMode::kGrey);
  EXPECT_NEAR(end_point_error(cv::Mat::zeros(gt.size(), CV_32FC2), gt, invalid).epe_px, 2.98, 0.01);
}

}  // namespace
}  // namespace thicket::perception
