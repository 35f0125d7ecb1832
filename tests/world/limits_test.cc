// One range per quantity of a forest (world/limits.h), held by every reader and writer: what
// the program writes, it reads back; what one loader refuses, every loader refuses.
#include "thicket/world/limits.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../support/scratch_dir.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/world/point_cloud.h"
#include "thicket/world/stem_map.h"
#include "thicket/world/world_file.h"

namespace thicket::world {
namespace {

namespace fs = std::filesystem;

fs::path limits_scratch(const std::string& name) { return test::scratch_dir() / name; }

std::string csv_error(const std::string& text) {
  try {
    parse_stem_map(text, "plot.csv");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

std::string world_error(const std::string& stems_yaml) {
  const fs::path p = limits_scratch("w.yml");
  { std::ofstream(p) << "format: 1\nstems:\n" << stems_yaml; }
  try {
    read_world_file(p.string());
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Limits, StemRangeNamesTheQuantityAndTheRange) {
  Stem s;
  EXPECT_EQ(stem_range_error(s), "");
  s.dbh_m = 50;
  EXPECT_EQ(stem_range_error(s), "dbh_m = 50: must be in (0, 10] m");
  s.dbh_m = 0.3;
  s.height_m = 500;
  EXPECT_NE(stem_range_error(s).find("height_m = 500: must be in [0, 200] m"), std::string::npos);
  s.height_m = 0;
  s.xy_m.y() = std::nan("");
  EXPECT_NE(stem_range_error(s).find("y_m = nan: must be finite"), std::string::npos);
}

// The cases of issue 19: each is refused by the CSV and the world-file loader alike.
TEST(Limits, CsvAndWorldFileRefuseTheSameStems) {
  struct Case {
    std::string x, dbh, height, what;
  };
  for (const Case& c : {Case{"5", "1e5", "10", "dbh_m"}, Case{"5", "1e4", "10", "dbh_m"},
                        Case{"5", "50", "10", "dbh_m"}, Case{"5", "0.3", "1e5", "height_m"},
                        Case{"5", "0.3", "500", "height_m"}, Case{"2e7", "0.3", "10", "x_m"}}) {
    const std::string csv =
        csv_error("x_m,y_m,dbh_m,height_m\n" + c.x + ",0," + c.dbh + "," + c.height + "\n");
    const std::string yml =
        world_error("  - [1, " + c.x + ", 0, " + c.dbh + ", " + c.height + "]\n");
    EXPECT_NE(csv.find(c.what + " = "), std::string::npos) << csv;
    EXPECT_NE(yml.find(c.what + " = "), std::string::npos) << yml;
    EXPECT_NE(csv.find("must be"), std::string::npos) << csv;
  }
}

TEST(Limits, NonFiniteRefusedEverywhere) {
  EXPECT_NE(csv_error("x_m,y_m,dbh_m\n5,0,nan\n"), "");
  EXPECT_NE(world_error("  - [1, 5, 0, .nan, 0]\n"), "");
  EXPECT_NE(world_error("  - [1, .inf, 0, 0.3, 0]\n"), "");
  const fs::path p = limits_scratch("extent.yml");
  { std::ofstream(p) << "format: 1\nextent_m: [.nan, 0, 10, 10]\nstems:\n  - [1, 5, 0, 0.3, 0]\n"; }
  try {
    read_world_file(p.string());
    ADD_FAILURE() << "a nan extent was read";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("extent_m min_x = nan"), std::string::npos) << e.what();
  }
}

// Round trip, as a property over seeded random stems within the ranges: written, read back,
// the same; and a stem beyond them is refused by the writer as by the reader.
TEST(Limits, WhatIsWrittenReadsBack) {
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> xy(-kMaxCoordinateM, kMaxCoordinateM), dbh(1e-3, kMaxDbhM),
      height(0, kMaxHeightM);
  for (int trial = 0; trial < 20; ++trial) {
    WorldSpec spec;
    spec.seed = rng();
    for (std::uint64_t i = 0; i < 5; ++i) {
      Stem s;
      s.id = i + 1;
      s.xy_m = {xy(rng), xy(rng)};
      s.dbh_m = trial == 0 ? kMaxDbhM : dbh(rng);
      s.height_m = trial == 0 ? kMaxHeightM : height(rng);
      spec.stems.push_back(s);
    }
    spec.extent = stems_extent(spec.stems);
    const fs::path p = limits_scratch("round.yml");
    write_world_file(p.string(), spec);
    const WorldSpec back = read_world_file(p.string());
    ASSERT_EQ(back.stems.size(), spec.stems.size());
    for (std::size_t i = 0; i < spec.stems.size(); ++i) {
      EXPECT_NEAR(back.stems[i].xy_m.x(), spec.stems[i].xy_m.x(), 1e-9 * kMaxCoordinateM);
      EXPECT_NEAR(back.stems[i].xy_m.y(), spec.stems[i].xy_m.y(), 1e-9 * kMaxCoordinateM);
      EXPECT_NEAR(back.stems[i].dbh_m, spec.stems[i].dbh_m, 1e-9 * kMaxDbhM);
      EXPECT_NEAR(back.stems[i].height_m, spec.stems[i].height_m, 1e-9 * kMaxHeightM);
    }
  }
  WorldSpec bad;
  bad.stems.push_back({1, Vec2(0, 0), 50, 0});
  bad.extent = stems_extent(bad.stems);
  EXPECT_THROW(write_world_file(limits_scratch("bad.yml").string(), bad), core::InputError);
}

// A generated tree is never taller than a world file may hold.
TEST(Limits, AllometryCannotExceedTheHeightLimit) {
  TreeShapeOptions o;
  core::ConfigSchema schema;
  describe(schema, "world.tree", o);
  EXPECT_NO_THROW(schema.validate());
  EXPECT_NO_THROW(schema.set("world.tree.height_base_m=1e308"));  // each key on its own...
  EXPECT_THROW(schema.validate(), core::ConfigError);             // ...but not the tree
  o = {};
  o.height_base_m = 150;
  o.height_scale_m = 0;
  o.height_jitter = 0.3;  // 195 m at most
  EXPECT_NO_THROW(core::validate(o, "world.tree"));
}

// Stems each within range but 1.8e7 m apart: the forest's index would not fit in memory;
// refused as bad input (it was std::bad_alloc), while a real plot's spread builds.
TEST(Limits, AForestTooSpreadOutIsRefusedNotAllocated) {
  WorldSpec spec;
  spec.stems = {{1, Vec2(5, 0), 0.3, 0}, {2, Vec2(9e6, -9e6), 0.3, 0}};
  try {
    build_forest(spec);
    ADD_FAILURE() << "built a forest spanning 9e6 m";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the forest spans"), std::string::npos) << e.what();
  }
  spec.stems[1].xy_m = Vec2(2000, 1000);
  EXPECT_EQ(build_forest(spec).trees().size(), 2u);
}

std::string ply_error(const std::string& bytes) {
  try {
    parse_ply_points(bytes, "p.ply");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Limits, PlyCountsAndCoordinatesAreChecked) {
  const std::string head = "ply\nformat binary_little_endian 1.0\n";
  // A huge count of an element without properties: refused at once, not looped over.
  EXPECT_NE(ply_error(head + "element junk 18446744073709551615\nelement vertex 0\n"
                             "property float x\nproperty float y\nproperty float z\nend_header\n")
                .find("no properties"),
            std::string::npos);
  // A vertex count smaller than the data.
  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_EQ(ply_error(ascii + "1 2 3\n"), "");
  EXPECT_NE(ply_error(ascii + "1 2 3\n4 5 6\n").find("after its last element"), std::string::npos);
  // A point beyond the coordinate range.
  EXPECT_NE(ply_error(ascii + "1 2147483648 3\n").find("y = 2.14748e+09: must be"),
            std::string::npos);
}

}  // namespace
}  // namespace thicket::world
