// thicket fly end to end in every perception mode, pose mode, vehicle and scenario: short seeded
// episodes that exit 0 and write the documented summary, the same summary again for the same
// seed, and bad mode names refused with the flag named. Monocular modes fly a model trained on
// a small data set made once per test program.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::run;
using nlohmann::json;

const std::string kSuite = "thicket_fly_modes_test";

fs::path scratch(const std::string& name) { return cli::scratch_in(kSuite, name); }

json summary(const fs::path& dir) { return cli::read_json(dir / "summary.json"); }

// Flies `args` with seed and distance and returns the summary; fails the test on a non-zero exit.
json fly(const std::string& name, const std::string& args, double distance_m, int seed = 5) {
  const fs::path out = scratch(name);
  const Outcome r = run("--quiet --seed " + std::to_string(seed) + " fly " + args + " --distance " +
                        std::to_string(distance_m) + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << args << "\n" << r.output;
  if (r.code != 0 || !fs::exists(out / "summary.json")) return json();
  for (const std::string f : {"summary.json", "trajectory.csv", "events.csv", "overhead.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << args << ": " << f;
  }
  return summary(out);
}

// The documented keys, and the relations between them.
void expect_documented(const json& j, double distance_m, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_TRUE(j.is_object());
  for (const std::string key :
       {"progress_m", "path_m", "heading_away_s", "longest_heading_away_s", "interventions_per_km",
        "interventions", "mean_distance_between_interventions_m", "trees_encountered",
        "trees_avoided_pct", "large_trees_avoided_pct", "small_trees_avoided_pct", "replan_ms_p50",
        "replan_ms_p99", "realtime_factor", "failures"}) {
    ASSERT_TRUE(j.contains(key)) << key;
  }
  int failures = 0;
  for (const std::string key : {"large_tree", "thin_tree", "foliage", "narrow_fov", "lost"}) {
    ASSERT_TRUE(j["failures"].contains(key)) << key;
    failures += j["failures"][key].get<int>();
  }
  const int interventions = j["interventions"].get<int>();
  EXPECT_EQ(failures, interventions);  // every intervention has one class
  const double flown = j["progress_m"].get<double>();
  EXPECT_FALSE(j["timed_out"].get<bool>());
  EXPECT_GE(flown, distance_m);
  EXPECT_LT(flown, distance_m + 5);
  EXPECT_NEAR(j["mean_distance_between_interventions_m"].get<double>(), flown / (interventions + 1),
              1e-6);
  for (const std::string key :
       {"trees_avoided_pct", "large_trees_avoided_pct", "small_trees_avoided_pct"}) {
    EXPECT_GE(j[key].get<double>(), 0.0) << key;
    EXPECT_LE(j[key].get<double>(), 100.0) << key;
  }
  EXPECT_GE(j["trees_encountered"].get<int>(), j["trees_avoided"].get<int>());
  EXPECT_GE(j["replan_ms_p99"].get<double>(), j["replan_ms_p50"].get<double>());
  EXPECT_GT(j["replan_ms_p50"].get<double>(), 0.0);
  EXPECT_GT(j["realtime_factor"].get<double>(), 0.0);
}

void expect_modes(const json& j, const std::string& vehicle, const std::string& perception,
                  const std::string& pose) {
  EXPECT_EQ(j.value("vehicle", ""), vehicle);
  EXPECT_EQ(j.value("perception", ""), perception);
  EXPECT_EQ(j.value("pose", ""), pose);
}

// Every key but the wall-time ones (realtime_factor, *_ms_*).
json without_wall_times(json j) {
  json out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "realtime_factor" || it.key().find("_ms_") != std::string::npos) continue;
    out[it.key()] = it.value();
  }
  return out;
}

TEST(FlyModes, KnownObstaclesFlowPoseAndRover) {
  const json known = fly("known", "--perception known-obstacles", 30);
  expect_documented(known, 30, "known-obstacles");
  expect_modes(known, "quadrotor", "known-obstacles", "groundtruth");
  EXPECT_GT(known["trees_encountered"].get<int>(), 0);
  // Another seed is another forest.
  const json other = fly("known_seed6", "--perception known-obstacles", 30, 6);
  EXPECT_NE(without_wall_times(known).dump(), without_wall_times(other).dump());
  // Fast through a dense forest: interventions, each with its class.
  // (Progress is the distance: at 5 m/s among one tree per 6.7 m^2 it needs more than the
  // default six times distance / speed of flight time.)
  const json dense = fly(
      "dense",
      "--perception known-obstacles --density 0.15 --speed 5 --set sim.flight.timeout_factor=30",
      30);
  expect_documented(dense, 30, "dense");
  EXPECT_GT(dense["interventions"].get<int>(), 0);

  const json flow = fly("flow", "--perception known-obstacles --pose flow", 30);
  expect_documented(flow, 30, "pose flow");
  expect_modes(flow, "quadrotor", "known-obstacles", "flow");
  ASSERT_TRUE(flow.contains("pose_error_mean_m"));
  EXPECT_GT(flow["pose_error_mean_m"].get<double>(), 0.0);  // an estimate, not the truth
  EXPECT_LT(flow["pose_error_mean_m"].get<double>(), 3.0);
  EXPECT_GT(flow["flow_pose_frames"].get<int>(), 0);

  const json rover = fly("rover", "--perception known-obstacles --vehicle rover", 30);
  expect_documented(rover, 30, "rover");
  expect_modes(rover, "rover", "known-obstacles", "groundtruth");
  EXPECT_LE(rover["speed_m_s"].get<double>(), known["speed_m_s"].get<double>());
}

TEST(FlyModes, RenderedDepthModesAndTheSameSeedAgain) {
  const std::string args = "--perception groundtruth-depth --predictions single";
  const json truth = fly("groundtruth_depth", args, 30);
  expect_documented(truth, 30, "groundtruth-depth");
  expect_modes(truth, "quadrotor", "groundtruth-depth", "groundtruth");
  EXPECT_EQ(truth.value("predictions", ""), "single");
  EXPECT_TRUE(
      fs::exists(fs::temp_directory_path() / kSuite / "groundtruth_depth" / "depth_examples.png"));
  const json again = fly("groundtruth_depth_again", args, 30);
  EXPECT_EQ(without_wall_times(truth).dump(2), without_wall_times(again).dump(2));

  const json stereo = fly("stereo_depth", "--perception stereo-depth --predictions single", 20);
  expect_documented(stereo, 20, "stereo-depth");
  expect_modes(stereo, "quadrotor", "stereo-depth", "groundtruth");
}

TEST(FlyModes, Scenarios) {
  const json rover_stereo = fly("rover_stereo", "--scenario rover-stereo", 10);  // at 1 m/s
  expect_documented(rover_stereo, 10, "rover-stereo");
  expect_modes(rover_stereo, "rover", "stereo-depth", "groundtruth");
  EXPECT_EQ(rover_stereo.value("scenario", ""), "rover-stereo");

  const json uav = fly("uav_known", "--scenario uav-known-obstacles", 30);
  expect_documented(uav, 30, "uav-known-obstacles");
  expect_modes(uav, "quadrotor", "known-obstacles", "groundtruth");

  // Hardware in the loop: a small virtual forest from a stem map, crossed again and again.
  const fs::path csv = scratch("virtual.csv");
  std::ofstream(csv) << "# virtual obstacles\nx_m,y_m,dbh_m\n"
                        "4,0.5,0.3\n8,-1,0.2\n11,1.5,0.4\n14,-0.5,0.12\n17,0.8,0.3\n";
  const json hil =
      fly("hil", "--scenario uav-hardware-in-the-loop --virtual-obstacles " + csv.string(), 30);
  expect_documented(hil, 30, "uav-hardware-in-the-loop");
  expect_modes(hil, "quadrotor", "known-obstacles", "groundtruth");
  EXPECT_NE(hil.value("forest", "").find("virtual obstacles of stem map"), std::string::npos)
      << hil.value("forest", "");
  EXPECT_GE(hil["crossings"].get<int>(), 2);  // the plot is 13 m long
  EXPECT_GT(hil["trees_encountered"].get<int>(), 0);
}

// One data set and one model for every monocular flight of this program.
class FlyMonocular : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path data = scratch("data");
    model_ = scratch("model.yml").string();
    setup_ = run("--quiet --seed 4 dataset generate --frames 40 --out " + data.string());
    if (setup_.code == 0) {
      setup_ = run("--quiet depth train --data " + data.string() + " --out " + model_);
    }
  }
  static Outcome setup_;
  static std::string model_;
};
Outcome FlyMonocular::setup_{-1, ""};
std::string FlyMonocular::model_;

TEST_F(FlyMonocular, SingleMultipleRoverAndTheWholeSystem) {
  ASSERT_EQ(setup_.code, 0) << setup_.output;
  const std::string model = " --model " + model_;

  const json single = fly("mono_single", "--perception monocular --predictions single" + model, 20);
  expect_documented(single, 20, "monocular single");
  expect_modes(single, "quadrotor", "monocular", "groundtruth");
  EXPECT_EQ(single.value("predictions", ""), "single");
  EXPECT_GT(single.value("depth_groups", 0), 0);

  const json multiple =
      fly("mono_multiple", "--perception monocular --predictions multiple" + model, 20);
  expect_documented(multiple, 20, "monocular multiple");
  EXPECT_EQ(multiple.value("predictions", ""), "multiple");

  const json rover = fly("rover_mono", "--scenario rover-monocular" + model, 10);  // at 1 m/s
  expect_documented(rover, 10, "rover-monocular");
  expect_modes(rover, "rover", "monocular", "groundtruth");

  const json whole = fly("whole", "--scenario whole-system" + model, 15);
  expect_documented(whole, 15, "whole-system");
  expect_modes(whole, "quadrotor", "monocular", "flow");
  EXPECT_EQ(whole.value("predictions", ""), "multiple");
  EXPECT_TRUE(whole.contains("pose_error_mean_m"));
  // Again on two threads (as make run flies on a two-core machine): the same flight.
  const json again = fly("whole_again", "--scenario whole-system --threads 2" + model, 15);
  EXPECT_EQ(without_wall_times(whole).dump(2), without_wall_times(again).dump(2));
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const fs::path flights = fs::temp_directory_path() / kSuite;  // scratch() would empty them
  const std::string path = bytes(flights / "whole" / "trajectory.csv");
  EXPECT_FALSE(path.empty());
  EXPECT_EQ(path, bytes(flights / "whole_again" / "trajectory.csv"));
}

TEST(FlyModes, BadModesExitTwoNamingTheFlag) {
  const fs::path out = scratch("bad");
  auto expect_refused = [&](const std::string& args, const std::string& flag) {
    const Outcome r = run("fly " + args + " --distance 10 --out " + out.string());
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(flag), std::string::npos) << args << "\n" << r.output;
  };
  expect_refused("--perception groundtruth-depth --predictions multiple", "--predictions");
  expect_refused("--scenario bogus", "--scenario bogus");
  expect_refused("--pose bogus", "--pose bogus");
  expect_refused("--vehicle blimp", "--vehicle blimp");
  expect_refused("--perception monocular --model /nonexistent/depth.yml",
                 "--model /nonexistent/depth.yml");
  expect_refused("--scenario uav-hardware-in-the-loop", "--virtual-obstacles");
  expect_refused("--scenario uav-hardware-in-the-loop --virtual-obstacles /nonexistent.csv",
                 "/nonexistent.csv");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
