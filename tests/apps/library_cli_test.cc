// `thicket library build` end to end: the library, the fan PNG and the dispersion CSV exist and
// agree with the options; --help explains the command; bad values exit 2 with nothing written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_run.h"
#include "thicket/core/image_io.h"
#include "thicket/planning/trajectory_library.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::run;

fs::path scratch(const std::string& name) {
  return cli::scratch_dir_in("thicket_library_cli_test", name);
}

TEST(LibraryCli, BuildWritesLibraryFanAndDispersion) {
  const fs::path dir = scratch("build");
  const fs::path lib = dir / "library.yml";
  const Outcome r =
      run("library build --candidates 2401 --select 78 --length-m 5 --out " + lib.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("kept 78 of 2401"), std::string::npos) << r.output;
  const planning::TrajectoryLibrary back = planning::TrajectoryLibrary::read_yaml(lib.string());
  ASSERT_EQ(back.size(), 78u);
  EXPECT_NEAR(back[0].length_m(), 5.0, 1e-9);
  EXPECT_EQ(back[0].candidate, 1200);
  const cv::Mat png = core::read_color_image((dir / "library.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_GT(png.cols, 200);
  std::ifstream csv(dir / "library_dispersion.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "pick,candidate,dispersion_m2");
  int rows = 0;
  double first = 0, last = 0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string pick, cand, disp;
    std::getline(ss, pick, ',');
    std::getline(ss, cand, ',');
    std::getline(ss, disp, ',');
    if (rows == 0) first = std::stod(disp);
    last = std::stod(disp);
    ++rows;
  }
  EXPECT_EQ(rows, 78);
  EXPECT_LT(last, first);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }

  // Another length and count through the options; --candidates 81 = 3^4.
  const fs::path small = dir / "small.yml";
  ASSERT_EQ(
      run("library build --candidates 81 --select 5 --length-m 3 --out " + small.string()).code, 0);
  const planning::TrajectoryLibrary s = planning::TrajectoryLibrary::read_yaml(small.string());
  EXPECT_EQ(s.size(), 5u);
  EXPECT_EQ(s.options().turn_rate_values, 3);
  EXPECT_NEAR(s[0].length_m(), 3.0, 1e-9);
  EXPECT_TRUE(fs::exists(dir / "small.png"));
  EXPECT_TRUE(fs::exists(dir / "small_dispersion.csv"));
}

TEST(LibraryCli, HelpExplainsTheCommand) {
  const Outcome r = run("library build --help");
  EXPECT_EQ(r.code, 0);
  for (const char* word :
       {"--candidates", "--select", "--length-m", "library.png", "dispersion", "Green and Kelly"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word << "\n" << r.output;
  }
  EXPECT_NE(run("--help").output.find("library"), std::string::npos);
}

TEST(LibraryCli, BadValuesExitTwoAndWriteNothing) {
  const fs::path dir = scratch("bad");
  const std::string out = " --out " + (dir / "l.yml").string();
  const struct {
    const char* args;
    const char* words;
  } cases[] = {
      {"library build --select 0", "planning.library.select"},
      {"library build --select 2402", "must be <= candidates"},
      {"library build --select many", "planning.library.select"},
      {"library build --length-m -1", "planning.library.length_m"},
      {"library build --candidates 2400", "--candidates 2400"},
      {"library build --candidates x", "--candidates x"},
      {"--set planning.library.segmnts=3 library build", "planning.library.segmnts"},
  };
  for (const auto& c : cases) {
    const Outcome r = run(std::string(c.args) + out);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.words), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
