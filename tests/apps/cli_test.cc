// The thicket command end to end: exit codes, messages, outputs (written whole or not at all).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "cli_run.h"
#include "thicket/core/image_io.h"
#include "thicket/experiment/settings.h"
#include "thicket/world/world_file.h"

namespace thicket::app {
using experiment::config_sections;
using experiment::dump_config;
using experiment::Settings;
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

using cli::Outcome;
using cli::run;

fs::path scratch(const std::string& name) { return cli::scratch_in("thicket_cli_test", name); }

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

// The names under "Subcommands:" in a help text.
std::vector<std::string> subcommands_of(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool listing = false;
  while (std::getline(in, line)) {
    if (line.rfind("Subcommands:", 0) == 0) {
      listing = true;
    } else if (listing && line.size() > 2 && line.compare(0, 2, "  ") == 0 && line[2] != ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    } else if (listing && line.empty()) {
      listing = false;
    }
  }
  return names;
}

// Every command and subcommand, found from the top-level help down, explains itself.
TEST(Cli, HelpOnEveryCommand) {
  std::vector<std::string> commands{""};
  int helped = 0;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const std::string cmd = commands[i];
    const Outcome r = run(cmd + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.output.find("Usage:"), std::string::npos) << cmd;
    EXPECT_NE(r.output.find("-h,--help"), std::string::npos) << cmd;
    ++helped;
    for (const std::string& sub : subcommands_of(r.output)) {
      commands.push_back(cmd.empty() ? sub : cmd + " " + sub);
    }
  }
  for (const std::string cmd : {"fly", "experiment", "dataset generate", "depth train",
                                "features select", "world import", "odometry"}) {
    EXPECT_NE(std::find(commands.begin(), commands.end(), cmd), commands.end()) << cmd;
  }
  EXPECT_GE(helped, 20);
  EXPECT_EQ(run("no-such-command").code, 2);
}

TEST(Cli, ConfigDumpListsEveryKeyWithUnitAndDescription) {
  const Outcome r = run("config dump");
  ASSERT_EQ(r.code, 0);
  Settings s;
  core::ConfigSchema schema;
  describe(schema, s);
  for (const auto& e : schema.entries()) {
    EXPECT_NE(r.output.find(e.key() + " = "), std::string::npos) << e.key();
    EXPECT_FALSE(e.description().empty()) << e.key();
  }
  EXPECT_NE(r.output.find("render.max_range_m = 60 [m]  # farther surfaces render as sky"),
            std::string::npos);
}

TEST(Cli, ConfigFilesHoldTheDefaultsOfTheirSection) {
  Settings s;
  core::ConfigSchema schema;
  describe(schema, s);
  for (const auto& section : config_sections()) {
    const fs::path p = fs::path(THICKET_SOURCE_DIR) / "config" / (section + ".yml");
    std::ifstream in(p);
    ASSERT_TRUE(in) << p;
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), dump_config(schema, section, true))
        << p << " is stale: regenerate with thicket config dump --yaml --section " << section;
    EXPECT_EQ(run("--config " + p.string() + " config dump").code, 0);
  }
  // The whole configuration as one file reads back too, every section written once.
  const fs::path dir = scratch("dump");
  fs::create_directories(dir);
  const std::string all = write(dir / "all.yml", dump_config(schema, "", true));
  const Outcome back = run("--config " + all + " config dump");
  EXPECT_EQ(back.code, 0) << back.output;
  // The same values: the dumps differ only in each key's source (" <all.yml:N>").
  std::string sourced = back.output;
  for (std::size_t at; (at = sourced.find(" <" + all)) != std::string::npos;) {
    sourced.erase(at, sourced.find('>', at) + 1 - at);
  }
  EXPECT_EQ(sourced, run("config dump").output);
}

// A vehicle's configuration (the ROS node's ~config): checked by its own rules, printed whole.
TEST(Cli, ConfigVehicleChecksAVehiclesFileAndPrintsItWhole) {
  const fs::path dir = scratch("vehicle");
  fs::create_directories(dir);
  const std::string file = write(dir / "vehicle.yml",
                                 "stack:\n  perception_rate_hz: 8\nrender:\n  down_camera:\n"
                                 "    width_px: 160\n    height_px: 120\n");
  const Outcome r = run("config vehicle " + file);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("perception_rate_hz: 8  #"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("down_camera:\n    width_px: 160  #"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("sim:"), std::string::npos);  // no simulator keys
  // What it prints is a vehicle file with the same values.
  const std::string again = write(dir / "again.yml", r.output);
  const Outcome back = run("config vehicle " + again);
  EXPECT_EQ(back.code, 0) << back.output;
  EXPECT_EQ(back.output, r.output);
  // A simulator key is refused, naming the key and the file; so are --config and --set.
  const std::string sim = write(dir / "sim.yml", "sim:\n  latency:\n    transport_s: 0.1\n");
  const Outcome refused = run("config vehicle " + sim);
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.output.find("sim.latency.transport_s (" + sim), std::string::npos)
      << refused.output;
  EXPECT_EQ(run("--set stack.perception_rate_hz=3 config vehicle " + file).code, 2);
}

// The defaults are the realistic world; config/worlds/clean.yml turns each of its parts off.
TEST(Cli, TheCleanWorldFileTurnsTheRealisticDefaultsOff) {
  const Outcome realistic = run("config dump");
  const Outcome clean =
      run("--config " + std::string(THICKET_SOURCE_DIR) + "/config/worlds/clean.yml config dump");
  ASSERT_EQ(clean.code, 0) << clean.output;
  const auto value = [](const std::string& dump, const std::string& key) {
    const std::size_t at = dump.find("\n" + key + " = ");
    if (at == std::string::npos) return std::string("(missing)");
    const std::size_t from = at + key.size() + 4;
    std::string v = dump.substr(from, dump.find(' ', from) - from);
    if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
    return v;
  };
  for (const auto& [key, real, off] :
       std::vector<std::array<std::string, 3>>{{"render.camera.profile", "realistic", "clean"},
                                               {"sim.latency.compute_fixed_s", "0.05", "0"},
                                               {"sim.latency.transport_s", "0.05", "0"},
                                               {"sim.quadrotor.gust_sigma_m_s", "0.5", "0"}}) {
    EXPECT_EQ(value(realistic.output, key), real) << key;
    EXPECT_EQ(value(clean.output, key), off) << key;
  }
}

TEST(Cli, ConfigErrorsExitTwoNamingKeyFileLineAndRule) {
  const fs::path dir = scratch("config");
  fs::create_directories(dir);
  const std::string bad = write(dir / "bad.yml", "render:\n  max_range_m: 40\n  max_rnage_m: 50\n");
  Outcome r = run("--config " + bad + " config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("render.max_rnage_m (" + bad +
                          ":3): unknown key (did you mean render.max_range_m?)"),
            std::string::npos)
      << r.output;
  r = run("--set render.max_range_m=0.5 config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("render.max_range_m = 0.5 (--set): must be >= 1"), std::string::npos)
      << r.output;
  r = run("--set sim.dataset.illuminations=summer,dusk config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("sim.dataset.illuminations (--set): a non-empty comma list of"),
            std::string::npos)
      << r.output;
  r = run("--set world.generator.density_per_m2=dense config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("expected a number, got 'dense'"), std::string::npos) << r.output;
  const std::string typed = write(dir / "typed.yml", "world:\n  tree:\n    crown_spheres: 2.5\n");
  r = run("--config " + typed + " config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("world.tree.crown_spheres (" + typed + ":3): expected an integer"),
            std::string::npos);
  const std::string rule =
      write(dir / "rule.yml", "world:\n  generator:\n    thin_dbh_min_m: 0.3\n");
  r = run("--config " + rule + " config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("world.generator.thin_dbh_max_m (default): must be >= thin_dbh_min_m"),
            std::string::npos)
      << r.output;
}

TEST(Cli, GenerateShowRenderWriteTheirOutputs) {
  const fs::path dir = scratch("outputs");
  fs::create_directories(dir);
  const std::string world = (dir / "w.yml").string();
  Outcome r = run("world generate --density 0.02 --extent 60x40 --seed 3 --quiet --out " + world);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto spec = world::read_world_file(world);
  EXPECT_NEAR(spec.stems.size() / (60.0 * 40.0), 0.02, 0.006);
  for (const auto& s : spec.stems) EXPECT_GT(s.height_m, 0);

  r = run("world show --world " + world + " --out " + (dir / "map.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(core::read_color_image((dir / "map.png").string()).empty());

  const fs::path out = dir / "front";
  r = run("render --world " + world +
          " --camera front --pose 0,0,1.5,0,0,0 --illumination low-sun --stereo --out " +
          out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f :
       {"rgb.png", "depth.pfm", "depth.png", "classes.png", "right_rgb.png", "right_depth.pfm"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const cv::Mat depth = core::read_pfm((out / "depth.pfm").string());
  EXPECT_EQ(depth.cols, 320);
  EXPECT_EQ(depth.rows, 240);
  // Same seed, same world, same image.
  const fs::path again = dir / "again";
  ASSERT_EQ(run("world generate --density 0.02 --extent 60x40 --seed 3 --quiet --out " +
                (dir / "w2.yml").string())
                .code,
            0);
  ASSERT_EQ(run("render --world " + (dir / "w2.yml").string() +
                " --illumination low-sun --quiet --out " + again.string())
                .code,
            0);
  EXPECT_EQ(cv::norm(core::read_color_image((out / "rgb.png").string()),
                     core::read_color_image((again / "rgb.png").string()), cv::NORM_L1),
            0);
}

TEST(Cli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  const std::string csv = write(dir / "plot.csv", "x_m,y_m,dbh_m\n1,2,0.3\n5,6,-1\n");
  Outcome r = run("world import --stem-map " + csv + " --out " + (dir / "w.yml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(csv + ":3: dbh_m = -1: must be in (0, 10] m"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "w.yml"));

  const std::string good = write(dir / "good.csv", "x_m,y_m,dbh_m\n5,0,0.3\n8,2,0.4\n");
  const fs::path out = dir / "render";
  r = run("render --stem-map " + good + " --pose 0,0,1.5,0,0 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--pose 0,0,1.5,0,0: expected x,y,z,yaw_deg,pitch_deg,roll_deg"),
            std::string::npos);
  r = run("render --stem-map " + good + " --illumination autumn --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("render.illumination = autumn (--illumination): must be one of"),
            std::string::npos)
      << r.output;
  r = run("render --stem-map " + good + " --set render.ground_image=/nonexistent.png --out " +
          out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent.png: cannot read"), std::string::npos) << r.output;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));
  r = run("world show --out " + (dir / "x.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("exactly one of --world"), std::string::npos);
  r = run("world generate --extent 10by10 --out " + (dir / "g.yml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("expected WxH"), std::string::npos);
  EXPECT_EQ(run("render --stem-map " + good + " --camera side").code, 2);

  // Review cases: each is bad input, exit 2 with a message, never an abort.
  r = run("--set 'render.front_camera.mount_xyz_m=[[1],2,3]' config dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("nested lists"), std::string::npos) << r.output;
  r = run("world generate --density 1 --extent 10x10 --out " + (dir / "dense.yml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("world.generator.density_per_m2 (--density): is too high"),
            std::string::npos)
      << r.output;
  r = run("world generate --extent 100000x100000 --out " + (dir / "huge.yml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("at most 40 km^2"), std::string::npos) << r.output;
  r = run("world show --stem-map " + good + " --out " + (dir / "o.xyz").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cannot encode an image as '.xyz'"), std::string::npos) << r.output;
  // A folder that is not an earlier render (a folder where a file would go): refused,
  // nothing is written into it, nothing is left over.
  const fs::path blocked = dir / "blocked";
  fs::create_directories(blocked / "depth.png");
  r = run("render --stem-map " + good + " --out " + blocked.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("exists and is not an earlier output (no rgb.png)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(blocked / "rgb.png"));
  int leftovers = 0;
  for (const auto& e : fs::directory_iterator(blocked))
    leftovers += e.path().filename() != "depth.png";
  EXPECT_EQ(leftovers, 0);
  // An earlier render is replaced whole: the right image of a stereo render does not stay
  // beside a later mono one.
  const fs::path again = dir / "again";
  ASSERT_EQ(run("--quiet render --stereo --stem-map " + good + " --out " + again.string()).code, 0);
  EXPECT_TRUE(fs::exists(again / "right_rgb.png"));
  ASSERT_EQ(run("--quiet render --stem-map " + good + " --out " + again.string()).code, 0);
  EXPECT_TRUE(fs::exists(again / "rgb.png"));
  EXPECT_FALSE(fs::exists(again / "right_rgb.png"));
}

TEST(Cli, ImportsTheLongleafPlot) {
  const fs::path csv = fs::path(THICKET_DATA_DIR) / "stem-maps/longleaf.csv";
  if (!fs::exists(csv)) GTEST_SKIP() << "no external data at " << csv;
  const fs::path dir = scratch("longleaf");
  fs::create_directories(dir);
  const Outcome r =
      run("world import --stem-map " + csv.string() + " --out " + (dir / "longleaf.yml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  EXPECT_EQ(world::read_world_file((dir / "longleaf.yml").string()).stems.size(), 584u);
}

TEST(Cli, StemMapsWithMultiStemTreesLoadWithAWarningOrRefuseWhenStrict) {
  const fs::path dir = scratch("stems");
  fs::create_directories(dir);
  // Lines 3+4 one position, lines 5+6 0.05 m apart: 5 stems, 3 trees.
  const std::string csv = write(dir / "plot.csv",
                                "x_m,y_m,dbh_m\n5,0,0.3\n15.28,44.26,0.3\n15.28,44.26,0.4\n"
                                "8,2,0.2\n8.05,2,0.2\n");
  const std::string warning = "thicket: warning: " + csv +
                              ": merged 4 stems into 2 trees (within 0.1 m, "
                              "world.stem_map.merge_within_m): lines 3+4, 5+6";
  Outcome r = run("--quiet world import --stem-map " + csv + " --out " + (dir / "w.yml").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  const auto spec = world::read_world_file((dir / "w.yml").string());
  ASSERT_EQ(spec.stems.size(), 3u);
  EXPECT_NEAR(spec.stems[1].dbh_m, 0.5, 1e-6);

  r = run("world show --stem-map " + csv + " --out " + (dir / "map.png").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;

  for (const std::string strict : {"world import --strict",
                                   "--set world.stem_map.strict=true "
                                   "world import"}) {
    r = run(strict + " --stem-map " + csv + " --out " + (dir / "strict.yml").string());
    EXPECT_EQ(r.code, 2) << strict;
    EXPECT_NE(r.output.find(csv + ":4: two trees at one position (15.28, 44.26): also on line 3"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(dir / "strict.yml"));
  }
  r = run("--set world.stem_map.merge_within_m=0.01 world import --strict --stem-map " + csv +
          " --out " + (dir / "w2.yml").string());
  EXPECT_EQ(r.code, 2);  // lines 3 and 4 still coincide
  r = run("world show --strict --stem-map " + csv + " --out " + (dir / "strict.png").string());
  EXPECT_EQ(r.code, 2) << r.output;

  r = run("--quiet fly --stem-map " + csv + " --distance 5 --out " + (dir / "fly").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  r = run("--quiet fly --strict --stem-map " + csv + " --out " + (dir / "fly2").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(csv + ":4: two trees at one position"), std::string::npos) << r.output;
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
