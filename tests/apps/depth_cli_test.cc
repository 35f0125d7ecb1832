// thicket dataset generate / depth train / eval / predict end to end on small data sets.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli_run.h"
#include "thicket/core/image_io.h"
#include "thicket/core/matrix_io.h"
#include "thicket/perception/depth_model.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::run;

fs::path scratch(const std::string& name) {
  return cli::scratch_in("thicket_depth_cli_test", name);
}

bool same_bytes(const fs::path& a, const fs::path& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(fa)), {});
  const std::string sb((std::istreambuf_iterator<char>(fb)), {});
  return !sa.empty() && sa == sb;
}

const std::string kSmall = "--quiet --set sim.dataset.frames_per_world=6 ";

TEST(DepthCli, GenerateTrainEvalPredict) {
  const fs::path data = scratch("data"), again = scratch("again");
  ASSERT_EQ(run(kSmall + "--seed 4 dataset generate --frames 24 --out " + data.string()).code, 0);
  ASSERT_EQ(run(kSmall + "--seed 4 dataset generate --frames 24 --out " + again.string()).code, 0);
  for (const std::string f :
       {"manifest.json", "labels.bin", "labels_groundtruth.bin", "features/flow.bin",
        "features/hog.bin", "features/tree.bin", "images/000023_prev.png"}) {
    EXPECT_TRUE(fs::exists(data / f)) << f;
  }
  // The same seed gives the same data set.
  for (const std::string f : {"labels.bin", "features/radon.bin", "features/tree.bin"}) {
    EXPECT_TRUE(same_bytes(data / f, again / f)) << f;
  }
  const cv::Mat labels = core::read_float_matrix((data / "labels.bin").string());
  EXPECT_EQ(labels.rows, 24);
  EXPECT_EQ(labels.cols, 300);
  double lo, hi;
  cv::minMaxLoc(labels, &lo, &hi);
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(hi, 30.0);
  EXPECT_LT(lo, 10.0);  // something near is seen in a forest

  const fs::path model = scratch("model.yml"), metrics = scratch("metrics.json");
  const Outcome train = run("depth train --data " + data.string() + " --out " + model.string());
  ASSERT_EQ(train.code, 0) << train.output;
  EXPECT_NE(train.output.find("held-out rmse"), std::string::npos) << train.output;
  const Outcome eval = run("--quiet depth eval --model " + model.string() + " --data " +
                           data.string() + " --out " + metrics.string());
  ASSERT_EQ(eval.code, 0) << eval.output;
  std::ifstream in(metrics);
  const auto j = nlohmann::json::parse(in);
  for (const std::string interp : {"nominal", "near", "far"}) {
    for (const std::string key :
         {"rmse_m", "abs_rel", "log10", "delta_1_25", "per_bin", "near_miss_rate"}) {
      EXPECT_TRUE(j.at(interp).contains(key)) << interp << "." << key;
    }
  }
  const double rmse = j["nominal"]["rmse_m"].get<double>();
  EXPECT_GT(rmse, 0.0);
  EXPECT_LT(rmse, 8.0);  // fitted to (most of) these frames: far better than guessing
  // The near interpretation is never farther than the nominal one, so it misses less.
  EXPECT_LE(j["near"]["near_miss_rate"].get<double>(),
            j["nominal"]["near_miss_rate"].get<double>());

  const fs::path pred = scratch("pred");
  const Outcome p = run("--quiet depth predict --model " + model.string() + " --prev " +
                        (data / "images/000003_prev.png").string() + " --image " +
                        (data / "images/000003.png").string() + " --out " + pred.string());
  ASSERT_EQ(p.code, 0) << p.output;
  for (const std::string f : {"nominal.pfm", "near.pfm", "far.pfm", "nominal.png", "overlay.png"}) {
    EXPECT_TRUE(fs::exists(pred / f)) << f;
  }
  // A model used on an image of another size fails clearly and writes nothing.
  const fs::path small = scratch("small.png"), bad_out = scratch("bad_pred");
  core::write_image(small.string(), cv::Mat(120, 160, CV_8UC3, cv::Scalar(40, 90, 60)));
  const Outcome wrong =
      run("depth predict --model " + model.string() + " --prev " + small.string() + " --image " +
          small.string() + " --out " + bad_out.string());
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.output.find("320x240"), std::string::npos) << wrong.output;
  EXPECT_FALSE(fs::exists(bad_out / "nominal.pfm"));
}

TEST(DepthCli, GenerateCachesOnlyTheGroupsAskedForAndTheSameValues) {
  const fs::path all = scratch("groups_all"), some = scratch("groups_some");
  const std::string gen = kSmall + "--seed 6 dataset generate --frames 12 --out ";
  ASSERT_EQ(run(gen + all.string()).code, 0);
  const Outcome g = run(gen + some.string() + " --groups tree,hog");
  ASSERT_EQ(g.code, 0) << g.output;
  const auto manifest = nlohmann::json::parse(std::ifstream(some / "manifest.json"));
  std::vector<std::string> names;
  for (const auto& group : manifest.at("groups")) names.push_back(group.at("name"));
  EXPECT_EQ(names, (std::vector<std::string>{"hog", "tree"}));  // the canonical order
  EXPECT_FALSE(fs::exists(some / "features/flow.bin"));
  EXPECT_FALSE(fs::exists(some / "features/radon.bin"));
  // The same frames and the same values as in the set of every group.
  for (const std::string f : {"labels.bin", "features/hog.bin", "features/tree.bin",
                              "images/000011.png", "images/000011_prev.png"}) {
    EXPECT_TRUE(same_bytes(all / f, some / f)) << f;
  }
  const Outcome train = run("--quiet depth train --data " + some.string() +
                            " --groups hog,tree --out " + scratch("some.yml").string());
  EXPECT_EQ(train.code, 0) << train.output;
  const fs::path none = scratch("none.yml"), bad_set = scratch("groups_bad");
  const Outcome missing = run("--quiet depth train --data " + some.string() +
                              " --groups hog,flow --out " + none.string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("holds no 'flow' features"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(none));
  const Outcome bad = run(gen + bad_set.string() + " --groups hog,bark");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("feature group 'bark'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(bad_set));
}

// The realistic camera profile changes the images, not the labels, and the set and its model
// say which profile made them; the same seed gives the same images again.
TEST(DepthCli, ARealisticCameraSetRecordsItsProfileAndKeepsTheLabels) {
  const fs::path clean = scratch("camera_clean"), real = scratch("camera_real"),
                 again = scratch("camera_real_again");
  const std::string gen = kSmall + "--seed 6 dataset generate --frames 6 --groups hog --out ";
  const std::string realistic = "--set render.camera.profile=realistic ";
  ASSERT_EQ(run("--set render.camera.profile=clean " + gen + clean.string()).code, 0);
  ASSERT_EQ(run(realistic + gen + real.string()).code, 0);
  ASSERT_EQ(run(realistic + gen + again.string()).code, 0);
  auto profile_of = [](const fs::path& dir) {
    return nlohmann::json::parse(std::ifstream(dir / "manifest.json")).at("camera_profile");
  };
  EXPECT_EQ(profile_of(clean), "clean");
  EXPECT_EQ(profile_of(real), "realistic");
  EXPECT_TRUE(same_bytes(clean / "labels.bin", real / "labels.bin"));
  EXPECT_FALSE(same_bytes(clean / "images/000003.png", real / "images/000003.png"));
  EXPECT_FALSE(same_bytes(clean / "features/hog.bin", real / "features/hog.bin"));
  EXPECT_TRUE(same_bytes(real / "images/000003.png", again / "images/000003.png"));
  EXPECT_TRUE(same_bytes(real / "images/000003_prev.png", again / "images/000003_prev.png"));
  const fs::path model = scratch("camera_real.yml");
  ASSERT_EQ(run("--quiet depth train --data " + real.string() + " --groups hog --out " +
                model.string())
                .code,
            0);
  EXPECT_EQ(perception::DepthModel::load(model.string()).camera_profile(), "realistic");
}

TEST(DepthCli, StereoLabelsFollowTheTruthWhereTheyExist) {
  const fs::path data = scratch("stereo");
  ASSERT_EQ(
      run(kSmall + "--seed 6 dataset generate --frames 6 --labels stereo --out " + data.string())
          .code,
      0);
  const cv::Mat stereo = core::read_float_matrix((data / "labels.bin").string());
  const cv::Mat truth = core::read_float_matrix((data / "labels_groundtruth.bin").string());
  std::vector<double> rel;
  int unknown = 0;
  for (int i = 0; i < static_cast<int>(stereo.total()); ++i) {
    const float s = stereo.at<float>(i), t = truth.at<float>(i);
    if (std::isnan(s)) {
      ++unknown;
    } else if (t < 15.0f) {
      rel.push_back(std::abs(s - t) / t);
    }
  }
  EXPECT_LT(unknown, static_cast<int>(stereo.total()) / 2);  // most patches find matches
  ASSERT_GT(rel.size(), 100u);
  std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
  EXPECT_LT(rel[rel.size() / 2], 0.15);  // median relative error of stereo labels
}

TEST(DepthCli, BadInputExitsTwoAndLeavesOtherFoldersAlone) {
  EXPECT_EQ(run("dataset generate --frames 0 --out " + scratch("zero").string()).code, 2);
  const Outcome labels = run("dataset generate --frames 2 --labels lidar");
  EXPECT_EQ(labels.code, 2);
  EXPECT_NE(labels.output.find("groundtruth or stereo"), std::string::npos);
  // A density the generator cannot place is named, not an internal error, and writes nothing.
  const fs::path crowded = scratch("crowded");
  const Outcome dense =
      run("--set sim.dataset.densities_per_m2=[0.9] dataset generate --frames 2 "
          "--out " +
          crowded.string());
  EXPECT_EQ(dense.code, 2) << dense.output;
  EXPECT_NE(dense.output.find("sim.dataset.densities_per_m2"), std::string::npos) << dense.output;
  EXPECT_FALSE(fs::exists(crowded));
  const fs::path precious = scratch("precious");
  fs::create_directories(precious);
  std::ofstream(precious / "thesis.tex") << "years of work";
  const Outcome refuse = run("dataset generate --frames 2 --out " + precious.string());
  EXPECT_EQ(refuse.code, 2);
  EXPECT_TRUE(fs::exists(precious / "thesis.tex"));
  const Outcome not_data = run("depth train --data " + precious.string());
  EXPECT_EQ(not_data.code, 2);
  EXPECT_NE(not_data.output.find("manifest.json"), std::string::npos);
  EXPECT_EQ(run("depth eval --model /nonexistent.yml --data " + precious.string()).code, 2);
  // An unknown group is named (not hidden behind the missing manifest).
  const Outcome groups = run("depth train --data " + precious.string() + " --groups hog,sonar");
  EXPECT_EQ(groups.code, 2);
  EXPECT_NE(groups.output.find("'sonar'"), std::string::npos) << groups.output;
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
