// The flow odometry on every ground with one default configuration (issue: odometry on any
// ground): the real aerial tiles of ../shared/data at three ground sampling distances, two
// heights and the three paths, the procedural ground, and synthetic grounds with little
// texture (a blurred tile, a faint tile, a repeating pattern). Each flight is scored as
// `thicket odometry eval` scores it; the quality it reports must fall where its error rises.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "thicket/core/image_io.h"
#include "thicket/experiment/odometry_eval.h"

namespace thicket::experiment {
namespace {

namespace fs = std::filesystem;

const fs::path kTiles = fs::path(THICKET_DATA_DIR) / "aerial-forest";
const fs::path kScratch = fs::temp_directory_path() / "thicket_odometry_grounds_test";

struct Ground {
  std::string name;  // a tile of kTiles, "procedural", or a synthetic ground made here
  double gsd_m = 0.1;
  std::string path = "figure8";
  double height_m = 1.5;
};

std::string label(const Ground& g) {
  std::string n = g.name.substr(0, g.name.find('.'));
  for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  const auto cm = [](double m) { return std::to_string(static_cast<int>(std::lround(m * 100))); };
  return n + "_" + cm(g.gsd_m) + "cm_" + g.path + "_" + cm(g.height_m) + "cm";
}

// Writes `img` to `out` through a file of this process's own, renamed into place: tests run
// in parallel processes and may make the same ground at once.
void write_once(const cv::Mat& img, const fs::path& out) {
  fs::create_directories(kScratch);
  const fs::path tmp = out.string() + ".tmp-" + std::to_string(::getpid()) + ".png";
  core::write_image(tmp.string(), img);
  fs::rename(tmp, out);
}

// The image file of a ground, made on first use for the synthetic ones; "" when the real
// data is absent.
std::string ground_file(const std::string& name) {
  if (name == "procedural") return name;
  const fs::path osbs = kTiles / "OSBS_029.png";
  if (name == "blurred" || name == "faint") {
    if (!fs::exists(osbs)) return "";
    const fs::path out = kScratch / (name + ".png");
    if (!fs::exists(out)) {
      const cv::Mat tile = core::read_color_image(osbs.string());
      cv::Mat img;
      if (name == "blurred") {
        cv::GaussianBlur(tile, img, cv::Size(0, 0), 3.0);  // 0.3 m of blur at 0.1 m/px
      } else {
        tile.convertTo(img, CV_8UC3, 0.08, 128 * 0.92);  // 8 % of the contrast
      }
      write_once(img, out);
    }
    return out.string();
  }
  if (name == "repeat") {
    const fs::path out = kScratch / (name + ".png");
    if (!fs::exists(out)) {
      cv::Mat motif(6, 6, CV_8UC3), img;  // one 6-texel motif: a period of 0.6 m at 0.1 m/px
      cv::RNG rng(3);
      rng.fill(motif, cv::RNG::UNIFORM, 90, 160);
      cv::repeat(motif, 70, 70, img);
      write_once(img, out);
    }
    return out.string();
  }
  const fs::path tile = kTiles / name;
  return fs::exists(tile) ? tile.string() : "";
}

OdometryEvalResult fly(const Ground& g, bool derotate = true, double seconds = 12.0,
                       const std::string& camera = "clean") {
  Settings s;
  // The odometry's own accuracy on each ground: the clean camera, unless asked (the
  // realistic one's vignetting, exposure and noise: docs/results.md, "Under the realistic
  // camera").
  s.render.camera.profile = camera;
  s.odometry_eval.height_m = g.height_m;
  s.odometry_eval.walk_height_m = g.height_m;
  OdometryEvalArgs a;
  a.ground = ground_file(g.name);
  a.gsd_m = g.gsd_m;
  a.path = g.path;
  a.speed_m_s = 2.0;
  a.seconds = seconds;
  a.no_derotation = !derotate;
  // A folder of this process's own (tests run in parallel), removed after.
  const fs::path out = kScratch / (label(g) + (derotate ? "" : "_norot") + "_" + camera + "-" +
                                   std::to_string(::getpid()));
  const OdometryEvalResult r = evaluate_odometry(s, a, 1, out);
  fs::remove_all(out);
  return r;
}

void PrintTo(const Ground& g, std::ostream* os) { *os << label(g); }

class OdometryOnGround : public testing::TestWithParam<Ground> {};

TEST_P(OdometryOnGround, StaysWithinThreePercent) {
  const Ground& g = GetParam();
  if (ground_file(g.name).empty()) GTEST_SKIP() << "no external data at " << kTiles;
  const OdometryEvalResult r = fly(g);
  EXPECT_LE(r.metrics.rpe_pct, 3.0) << label(g);
  EXPECT_LE(r.metrics.drift_pct, 3.0) << label(g);
  EXPECT_GT(r.measured_pct, 80.0) << label(g);
}

const char* const kRealTiles[] = {"OSBS_029.png", "SOAP_061.png",
                                  "2019_BLAN_3_751000_4330000_image_crop.jpg",
                                  "2019_YELL_2_541000_4977000_image_crop.png"};

std::vector<Ground> real_grounds() {
  std::vector<Ground> out;
  for (const char* t : kRealTiles) {
    out.push_back({t, 0.1, "figure8", 1.5});
    out.push_back({t, 0.05, "line", 1.5});
    out.push_back({t, 0.2, "line", 1.5});
    out.push_back({t, 0.1, "walk", 1.5});
    out.push_back({t, 0.1, "figure8", 0.8});
    out.push_back({t, 0.1, "figure8", 3.0});
  }
  return out;
}

std::vector<Ground> synthetic_grounds() {
  std::vector<Ground> out{{"procedural", 0.1, "figure8", 1.5}, {"procedural", 0.1, "walk", 1.5}};
  for (const char* t : {"blurred", "faint", "repeat"}) {
    for (const double gsd : {0.05, 0.1, 0.2}) out.push_back({t, gsd, "figure8", 1.5});
  }
  return out;
}

std::string name_of(const testing::TestParamInfo<Ground>& info) { return label(info.param); }

INSTANTIATE_TEST_SUITE_P(RealTiles, OdometryOnGround, testing::ValuesIn(real_grounds()), name_of);
INSTANTIATE_TEST_SUITE_P(Synthetic, OdometryOnGround, testing::ValuesIn(synthetic_grounds()),
                         name_of);

// Under the realistic camera: its vignetting and exposure steps, which do not move with the
// ground, pulled the flow toward zero on these smooth tiles (12 s each, the odometry before
// each frame was divided by its local mean and smoothed: OSBS 2.21 %, BLAN 40.3 %). The
// tiles with texture at every scale within 1 %, the smooth ones (BLAN, YELL) within 3 %.
class OdometryUnderTheRealisticCamera : public testing::TestWithParam<Ground> {};

TEST_P(OdometryUnderTheRealisticCamera, StaysWithinItsBound) {
  const Ground& g = GetParam();
  if (ground_file(g.name).empty()) GTEST_SKIP() << "no external data at " << kTiles;
  const bool smooth = g.name.rfind("2019_", 0) == 0;  // the BLAN and YELL tiles
  const double bound_pct = smooth ? 3.0 : 1.0;
  const OdometryEvalResult r = fly(g, true, 12.0, "realistic");
  EXPECT_LE(r.metrics.rpe_pct, bound_pct) << label(g);
  EXPECT_LE(r.metrics.drift_pct, bound_pct) << label(g);
  EXPECT_GT(r.measured_pct, smooth ? 70.0 : 95.0) << label(g);
}

std::vector<Ground> realistic_grounds() {
  std::vector<Ground> out{{"procedural", 0.1, "figure8", 1.5}};
  for (const char* t : kRealTiles) out.push_back({t, 0.1, "figure8", 1.5});
  return out;
}

INSTANTIATE_TEST_SUITE_P(RealTiles, OdometryUnderTheRealisticCamera,
                         testing::ValuesIn(realistic_grounds()), name_of);

// Fainter still: the BLAN tile seen from 0.8 m, and at 0.2 m/px (a texel spans 40 px), where
// the features fail and the whole image carries the odometry. Aligned on frames as tracked,
// the noise's gradients pulled its shift toward zero (8.1 % and 25.4 % over 12 s, drift 16.8
// and 21.5 %); on frames smoothed further by 3 px, 1.6 and 5.9 % (drift 0.3 and 5.2 %).
class OdometryOverFaintGround : public testing::TestWithParam<Ground> {};

TEST_P(OdometryOverFaintGround, StaysWithinEightPercent) {
  const Ground& g = GetParam();
  if (ground_file(g.name).empty()) GTEST_SKIP() << "no external data at " << kTiles;
  const OdometryEvalResult r = fly(g, true, 12.0, "realistic");
  EXPECT_LE(r.metrics.rpe_pct, 8.0) << label(g);
  EXPECT_LE(r.metrics.drift_pct, 8.0) << label(g);
  EXPECT_GT(r.measured_pct, 20.0) << label(g);
}

INSTANTIATE_TEST_SUITE_P(RealTiles, OdometryOverFaintGround,
                         testing::Values(Ground{kRealTiles[2], 0.1, "figure8", 0.8},
                                         Ground{kRealTiles[2], 0.2, "line", 1.5}),
                         name_of);

TEST(OdometryGrounds, DerotationAtLeastHalvesTheErrorOnTheRealTiles) {
  for (const char* t : kRealTiles) {
    const Ground g{t, 0.1, "figure8", 1.5};
    if (ground_file(t).empty()) GTEST_SKIP() << "no external data at " << kTiles;
    const double with = fly(g, true).metrics.rpe_pct, without = fly(g, false).metrics.rpe_pct;
    EXPECT_LE(2.0 * with, without) << t << ": " << with << " % against " << without << " %";
  }
}

TEST(OdometryGrounds, TheQualityFallsWhereTheErrorRises) {
  const std::string yell = kRealTiles[3];
  if (ground_file("blurred").empty() || ground_file(yell).empty()) {
    GTEST_SKIP() << "no external data at " << kTiles;
  }
  // A rich ground against a blurred one: fewer updates measured by the features, a larger
  // error.
  const OdometryEvalResult rich = fly({"OSBS_029.png", 0.1, "figure8", 1.5});
  const OdometryEvalResult blurred = fly({"blurred", 0.2, "figure8", 1.5});
  EXPECT_GT(rich.features_ok_pct, blurred.features_ok_pct + 5.0);
  EXPECT_LT(2.0 * rich.metrics.rpe_pct, blurred.metrics.rpe_pct);
  // The Yellowstone tile at 0.2 m/px: the figure-8 crosses a saturated white patch some
  // metres wide, where nothing can be measured; the report says for how long.
  const OdometryEvalResult white = fly({yell, 0.2, "figure8", 1.5}, true, 30.0);
  EXPECT_LT(white.measured_pct, 95.0);
  EXPECT_GT(white.longest_unmeasured_s, 1.0);
  EXPECT_LT(2.0 * rich.metrics.rpe_pct, white.metrics.rpe_pct);
}

}  // namespace
}  // namespace thicket::experiment
