// Issue 19, end to end: extreme numbers, clamped flags, a command's own input as its output,
// folders that are not earlier outputs. Each is refused with exit 2 and a message stating the
// rule, before any work is done; nothing is left behind.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_run.h"
#include "thicket/core/image_io.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::run;

fs::path scratch(const std::string& name) { return cli::scratch_in("thicket_bad_input_cli", name); }

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Exit 2, the message holds `says`, and `out` does not exist afterwards.
void expect_refused(const std::string& args, const std::string& says, const fs::path& out) {
  const Outcome r = run("--quiet " + args + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(says), std::string::npos) << args << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out)) << args;
}

TEST(BadInputCli, SeedIsAWholeNumberInRange) {
  const fs::path out = scratch("seed.yml");
  for (const char* seed : {"-1", "1e23", "18446744073709551616"}) {
    expect_refused(std::string("--seed ") + seed + " world generate --extent 10x10",
                   "expected a whole number in [0, 18446744073709551615]", out);
  }
  EXPECT_EQ(
      run("--quiet --seed 18446744073709551615 world generate --extent 10x10 --out " + out.string())
          .code,
      0);
  EXPECT_NE(read(out).find("seed: 18446744073709551615"), std::string::npos);
}

TEST(BadInputCli, FlightNumbersThatWouldHangAreRefused) {
  const fs::path out = scratch("fly");
  expect_refused("fly --speed 1e-300 --distance 1", "control.pursuit.max_speed_m_s", out);
  expect_refused("fly --speed 0 --distance 1", "must be >= 0.05, <= 30", out);
  expect_refused("fly --distance inf", "sim.flight.distance_m", out);
  expect_refused("fly --distance 1e308", "<= 1e+07", out);
  expect_refused("--set world.streaming.window_m=1e7 fly --distance 5",
                 "world.streaming.window_m = 1e+07 (--set): must be >= 20, <= 1000", out);
  expect_refused("dataset generate --frames 1000000000", "must be in [1, 1000000]", out);
  expect_refused("odometry eval --speed 1e308 --seconds 0.1", "--speed", out);
  expect_refused("odometry eval --ground /nonexistent.png --gsd-m 1e308 --seconds 0.1",
                 "render.ground_image_gsd_m = 1e+308", out);
  // The procedural ground has its own scale: a --gsd-m there would be ignored.
  expect_refused("odometry eval --gsd-m 0.05 --seconds 0.1", "--ground procedural", out);
}

// An empty value is refused, not taken for the default.
TEST(BadInputCli, AnEmptyArgumentIsRefused) {
  const fs::path out = scratch("empty");
  for (const char* flag : {"--distance", "--speed", "--density", "--illumination"}) {
    expect_refused(std::string("fly ") + flag + " ''",
                   std::string("an empty argument after ") + flag, out);
  }
  expect_refused("--seed '' world generate --extent 10x10", "an empty argument after --seed",
                 scratch("empty.yml"));
}

// A mode that the scenario sets, given otherwise, is refused rather than overwritten.
TEST(BadInputCli, AScenarioAndAModeThatContradictsItAreRefused) {
  const fs::path out = scratch("scenario");
  expect_refused("fly --scenario whole-system --perception blind",
                 "--scenario whole-system sets --perception monocular; --perception blind "
                 "contradicts it",
                 out);
  expect_refused("fly --scenario uav-known-obstacles --vehicle rover", "--vehicle rover", out);
  expect_refused("fly --scenario whole-system --predictions single", "--predictions single", out);
  // Given as the mode's default value, on the command line: still a contradiction.
  expect_refused("fly --scenario rover-stereo --perception known-obstacles",
                 "sets --perception stereo-depth; --perception known-obstacles contradicts it",
                 out);
  expect_refused("fly --scenario whole-system --pose groundtruth", "--pose groundtruth", out);
  // The scenario's own mode given again is fine.
  EXPECT_EQ(run("--quiet fly --scenario uav-known-obstacles --vehicle quadrotor --distance 1 "
                "--out " +
                out.string())
                .code,
            0);
}

TEST(BadInputCli, ARenderPoseIsSixFiniteNumbersInRange) {
  const fs::path out = scratch("pose");
  expect_refused("render --pose nan,0,1.5,0,0,0", "x must be finite", out);
  expect_refused("render --pose 0,0,1.5,0,0,inf", "roll_deg must be finite", out);
  expect_refused("render --pose 0,0,1.5,0,100,0", "pitch_deg must be finite, within +-90", out);
  expect_refused("render --pose 1,2,3,4,5,6,", "(6 numbers)", out);
}

TEST(BadInputCli, StemsBeyondTheRangeAreRefusedAtImport) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "stems");
  const fs::path out = dir / "w.yml";
  // (All the loaders' cases are in tests/world/limits_test.cc; here the commands.)
  for (const std::string line : {"5,0,1e5,", "5,0,50,", "5,0,0.3,1e5"}) {
    const std::string csv = write(dir / "s.csv", "x_m,y_m,dbh_m,height_m\n" + line + "\n");
    expect_refused("world import --stem-map " + csv, "s.csv:2: ", out);
  }
  expect_refused("fly --distance 1 --stem-map " + (dir / "s.csv").string(),
                 "height_m = 100000: must be in [0, 200] m", dir / "flight");
  // Each stem in range, but 1.8e7 m apart: refused naming the file (was std::bad_alloc).
  const std::string far = write(dir / "far.csv", "x_m,y_m,dbh_m\n5,0,0.3\n9e6,-9e6,1\n");
  expect_refused("fly --distance 1 --stem-map " + far, "far.csv: the forest spans", dir / "flight");
}

TEST(BadInputCli, WorldShowScaleAndExtentAreChecked) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "show");
  const std::string csv = write(dir / "s.csv", "x_m,y_m,dbh_m\n5,0,0.3\n8,2,0.4\n");
  for (const char* px : {"1e6", "inf", "-1", "nan"}) {
    expect_refused("world show --stem-map " + csv + " --px-per-m " + px, "--px-per-m",
                   dir / "o.png");
  }
  for (const char* extent : {"[0, 0, .inf, 10]", "[-1e308, 0, 10, 10]"}) {
    const std::string w = write(dir / "w.yml", std::string("format: 1\nextent_m: ") + extent +
                                                   "\nstems:\n  - [1, 5, 0, 0.3, 0]\n");
    expect_refused("world show --world " + w, "extent_m", dir / "o.png");
  }
}

TEST(BadInputCli, ImportDoesNotOverwriteItsInput) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "same");
  const std::string text = "x_m,y_m,dbh_m\n5,0,0.3\n";
  const std::string csv = write(dir / "s.csv", text);
  const Outcome r = run("--quiet world import --stem-map " + csv + " --out " + csv);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is the stem map being imported"), std::string::npos) << r.output;
  EXPECT_EQ(read(csv), text);
}

// The other commands that read files: --out may not be an input, nor lie inside an input
// folder; the input is left as it was.
TEST(BadInputCli, NoCommandOverwritesItsInput) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "inputs");
  const std::string gt = (dir / "gt.pfm").string();
  core::write_pfm(gt, cv::Mat(4, 4, CV_32F, cv::Scalar(2.0f)));
  const std::string before = read(gt);
  Outcome r = run("--quiet stereo eval --disparity " + gt + " --gt " + gt + " --out " + gt);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is the input --disparity"), std::string::npos) << r.output;
  EXPECT_EQ(read(gt), before);
  fs::create_directories(dir / "set");
  std::ofstream(dir / "set" / "manifest.json") << "{}";
  r = run("--quiet depth train --data " + (dir / "set").string() + " --out " +
          (dir / "set" / "manifest.json").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is inside the input --data"), std::string::npos) << r.output;
  EXPECT_EQ(read(dir / "set" / "manifest.json"), "{}");
  // A folder output is replaced whole: one that holds an input is refused, the input kept.
  fs::create_directories(dir / "pair");
  core::write_image((dir / "pair" / "l.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(9)));
  r = run("--quiet stereo --left " + (dir / "pair" / "l.png").string() + " --right " +
          (dir / "pair" / "l.png").string() + " --calib " + gt + " --out " +
          (dir / "pair").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds the input --left"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "pair" / "l.png"));
}

// A flight's bag is an output too: never over an input, a device or a pipe.
TEST(BadInputCli, ABagIsNotWrittenOverAnInputOrADevice) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "bag");
  const std::string world = (dir / "w.yml").string();
  ASSERT_EQ(run("--quiet world generate --extent 10x10 --out " + world).code, 0);
  const std::string before = read(world);
  const Outcome r = run("--quiet fly --world " + world + " --bag " + world +
                        " --distance 2 --out " + (dir / "f").string());
  if (r.output.find("built without ROS") != std::string::npos) GTEST_SKIP() << r.output;
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--bag " + world + ": is the input --world"), std::string::npos)
      << r.output;
  EXPECT_EQ(read(world), before);
  ASSERT_EQ(mkfifo((dir / "p").c_str(), 0600), 0);
  const Outcome pipe = run("--quiet fly --bag " + (dir / "p").string() + " --distance 2 --out " +
                           (dir / "g").string());
  EXPECT_EQ(pipe.code, 2) << pipe.output;
  EXPECT_NE(pipe.output.find("is not a regular file"), std::string::npos) << pipe.output;
  EXPECT_TRUE(fs::is_fifo(dir / "p"));
}

// A device, a pipe or a link at --out is refused, not replaced by a regular file.
TEST(BadInputCli, AnOutputThatIsNotARegularFileIsRefused) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "pipe");
  ASSERT_EQ(mkfifo((dir / "p").c_str(), 0600), 0);
  const Outcome r = run("--quiet world generate --extent 10x10 --out " + (dir / "p").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a regular file"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_fifo(dir / "p"));
}

TEST(BadInputCli, StereoCalibNdispHasTheConfigLimit) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "stereo");
  core::write_image((dir / "l.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 90, 90)));
  core::write_image((dir / "r.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 90, 90)));
  const std::string calib =
      write(dir / "calib.txt",
            "cam0=[50 0 32; 0 50 24; 0 0 1]\ndoffs=0\nbaseline=100\nwidth=64\nheight=48\n"
            "ndisp=50000\n");
  expect_refused("stereo --left " + (dir / "l.png").string() + " --right " +
                     (dir / "r.png").string() + " --calib " + calib,
                 "ndisp = 50000: must be in [0, 1024]", dir / "out");
}

TEST(BadInputCli, ExperimentOutMustBeANewFolderOrAnEarlierExperiment) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "experiment");
  const std::string plan = write(dir / "plan.yml",
                                 "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 1}\n"
                                 "conditions:\n  - {name: a, perception: known-obstacles}\n");
  const std::string file = write(dir / "a_file", "x");
  Outcome r = run("--quiet experiment --no-plots --plan " + plan + " --out " + file);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a folder"), std::string::npos) << r.output;
  const fs::path other = dir / "other";
  fs::create_directories(other);
  write(other / "notes.txt", "mine");
  r = run("--quiet experiment --no-plots --plan " + plan + " --out " + other.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not an earlier experiment"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(other / "runs"));
}

// The second condition's stem map is bad: refused before the first condition flies.
TEST(BadInputCli, PlanIsCheckedWholeBeforeAnyFlight) {
  const fs::path dir = cli::scratch_dir_in("thicket_bad_input_cli", "plan");
  write(dir / "bad.csv", "x_m,y_m,dbh_m\n5,0,nan\n");
  const std::string plan =
      write(dir / "plan.yml",
            "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 1}\nconditions:\n"
            "  - {name: a, perception: known-obstacles}\n"
            "  - {name: b, perception: known-obstacles, stem_map_path: " +
                (dir / "bad.csv").string() +
                "}\n"
                "  - {name: c, scenario: uav-hardware-in-the-loop}\n");
  const fs::path out = dir / "out";
  const Outcome r = run("--quiet experiment --no-plots --plan " + plan + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("condition b"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "runs")) << "flew before the whole plan was checked";
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
