// `thicket odometry eval` end to end: outputs and their known answers on short flights, the
// real aerial ground tile when ../shared/data is present, and exit 2 for bad values.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.h"
#include "thicket/core/image_io.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::read_json;
using cli::run;

fs::path scratch(const std::string& name) {
  return cli::scratch_in("thicket_odometry_cli_test", name);
}

TEST(OdometryCli, HelpNamesEveryOptionAndMetric) {
  const Outcome r = run("odometry eval --help");
  EXPECT_EQ(r.code, 0);
  for (const char* word :
       {"--ground", "--gsd-m", "--path", "--speed", "--seconds", "--rate-hz", "--no-derotation",
        "rpe_3s_pct", "drift_pct", "velocity_rmse_mps", "updates_rejected_pct", "features_ok_pct",
        "measured_pct", "whole_image_pct", "whole_image_ms_p50", "longest_unmeasured_s",
        "update_ms_p50", "tracks.png"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word << "\n" << r.output;
  }
}

TEST(OdometryCli, ALineOverProceduralGroundWritesTheMetricsTrackAndPlot) {
  const fs::path out = scratch("line");
  const Outcome r = run("--quiet --out " + out.string() +
                        " odometry eval --path line --speed 1.5 --seconds 4 --rate-hz 60");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = read_json(out / "metrics.json");
  for (const char* key : {"rpe_3s_pct", "drift_pct", "velocity_rmse_mps", "updates_rejected_pct",
                          "features_ok_pct", "measured_pct", "whole_image_pct",
                          "whole_image_ms_p50", "longest_unmeasured_s", "update_ms_p50"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // 6 m travelled: the known answer is the line itself, to a few per cent.
  EXPECT_NEAR(j.at("path_length_m").get<double>(), 6.0, 0.01);
  EXPECT_EQ(j.at("updates").get<int>(), 240);
  EXPECT_GT(j.at("rpe_windows").get<int>(), 0);
  EXPECT_LT(j.at("rpe_3s_pct").get<double>(), 3.0);
  EXPECT_LT(j.at("drift_pct").get<double>(), 3.0);
  EXPECT_LT(j.at("velocity_rmse_mps").get<double>(), 0.1);
  EXPECT_LT(j.at("updates_rejected_pct").get<double>(), 5.0);
  EXPECT_NEAR(j.at("measured_pct").get<double>(),
              100.0 - j.at("updates_rejected_pct").get<double>(), 1e-9);
  EXPECT_LE(j.at("features_ok_pct").get<double>(), j.at("measured_pct").get<double>());
  EXPECT_GT(j.at("update_ms_p50").get<double>(), 0.0);
  const cv::Mat png = core::read_color_image((out / "tracks.png").string());
  EXPECT_EQ(png.cols, 800);
  std::ifstream csv(out / "track.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,true_x_m", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 241);
}

TEST(OdometryCli, TheSameSeedGivesTheSameMetrics) {
  const fs::path a = scratch("seed_a"), b = scratch("seed_b");
  const std::string args = " odometry eval --path walk --speed 1.2 --seconds 1 --rate-hz 60";
  ASSERT_EQ(run("--quiet --seed 3 --out " + a.string() + args).code, 0);
  ASSERT_EQ(run("--quiet --seed 3 --out " + b.string() + args).code, 0);
  auto ja = read_json(a / "metrics.json"), jb = read_json(b / "metrics.json");
  EXPECT_TRUE(ja.at("rpe_3s_pct").is_null()) << ja;  // 1 s: no 3 s window, no RPE
  EXPECT_EQ(ja.at("rpe_windows"), 0);
  EXPECT_EQ(ja.at("drift_pct"), jb.at("drift_pct"));
  EXPECT_EQ(ja.at("velocity_rmse_mps"), jb.at("velocity_rmse_mps"));
}

TEST(OdometryCli, BadValuesExit2NamingThemAndWriteNothing) {
  const fs::path out = scratch("bad");
  for (const std::string& args :
       {std::string("--speed -1"), std::string("--path circle"), std::string("--rate-hz 0"),
        std::string("--seconds 0"), std::string("--seconds 0.01 --rate-hz 60"),
        std::string("--gsd-m 0 --ground ") + out.string() + ".png",
        std::string("--ground /nonexistent/ground.png"), std::string("--speed fast")}) {
    const Outcome r = run("--out " + out.string() + " odometry eval " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    const std::string flag = args.substr(0, args.find(' '));
    EXPECT_NE(r.output.find(flag), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const Outcome r = run("--set odometry.flow.decay=2 odometry eval");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("odometry.flow.decay"), std::string::npos) << r.output;
}

TEST(OdometryCli, AFigure8OverTheRealAerialTileTracks) {
  const fs::path tile = fs::path(THICKET_DATA_DIR) / "aerial-forest" / "OSBS_029.png";
  if (!fs::exists(tile)) {
    GTEST_SKIP() << "no external data at " << tile << " (configure THICKET_DATA_DIR)";
  }
  const fs::path out = scratch("osbs");
  const Outcome r = run("--quiet --out " + out.string() + " odometry eval --ground " +
                        tile.string() + " --gsd-m 0.1 --path figure8 --speed 2 --seconds 5");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = read_json(out / "metrics.json");
  EXPECT_LT(j.at("rpe_3s_pct").get<double>(), 5.0);
  EXPECT_LT(j.at("updates_rejected_pct").get<double>(), 10.0);
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
