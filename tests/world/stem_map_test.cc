#include "thicket/world/stem_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::world {
namespace {

std::string error_of(const std::string& text, const StemMapOptions& opts = {}) {
  try {
    parse_stem_map(text, "plot.csv", opts);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StemMap, ReadsTheLongleafPlot) {
  const auto path = std::filesystem::path(THICKET_DATA_DIR) / "stem-maps/longleaf.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no external data at " << path;
  const StemMap map = read_stem_map(path.string());
  const auto& stems = map.stems;
  EXPECT_EQ(stems.size(), 584u);
  EXPECT_TRUE(map.warnings.empty()) << map.warnings.front();  // its closest trees are 0.2 m apart
  double min_x = 1e9, max_x = -1e9;
  for (const auto& s : stems) {
    EXPECT_GT(s.dbh_m, 0);
    min_x = std::min(min_x, s.xy_m.x()), max_x = std::max(max_x, s.xy_m.x());
  }
  EXPECT_GE(min_x, 0);
  EXPECT_LE(max_x, 200);
  EXPECT_NEAR(stems.size() / (200.0 * 200.0), 0.0146, 0.0005);  // README's density
}

TEST(StemMap, OptionalColumnsAndComments) {
  const auto stems =
      parse_stem_map("# c\nspecies,x_m,y_m,dbh_m,height_m\npine,1,2,0.3,18\noak,4,5,0.2,\n", "p")
          .stems;
  ASSERT_EQ(stems.size(), 2u);
  EXPECT_EQ(stems[0].xy_m, Vec2(1, 2));
  EXPECT_DOUBLE_EQ(stems[0].height_m, 18);
  EXPECT_DOUBLE_EQ(stems[1].height_m, 0);
  EXPECT_NE(stems[0].id, stems[1].id);
}

TEST(StemMap, EachErrorNamesTheLineAndWhat) {
  EXPECT_EQ(error_of("x_m,y_m\n1,2\n"), "plot.csv:1: header lacks the required column 'dbh_m'");
  EXPECT_NE(error_of("x_m,y_m,dbh_m\n1,2,0.3\n3,4\n").find("plot.csv:3: missing column 'dbh_m'"),
            std::string::npos);
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0.3\nabc,4,0.2\n"),
            "plot.csv:3: column 'x_m' is not a number: 'abc'");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,-0.3\n"),
            "plot.csv:2: dbh_m = -0.3: must be in (0, 10] m");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0\n"), "plot.csv:2: dbh_m = 0: must be in (0, 10] m");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0.3\n1,2,inf\n"),
            "plot.csv:3: column 'dbh_m' is not a number: 'inf'");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\nnan,2,0.3\n"),
            "plot.csv:2: column 'x_m' is not a number: 'nan'");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m,height_m\n1,2,0.3,-4\n"),
            "plot.csv:2: height_m = -4: must be in [0, 200] m (0: from the allometry)");
  EXPECT_NE(error_of("# only a comment\n").find("no header"), std::string::npos);
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1e300,2,0.3\n"),
            "plot.csv:2: x_m = 1e+300: must be finite and in [-1e7, 1e7] m");
  EXPECT_EQ(parse_stem_map("\xEF\xBB\xBFx_m,y_m,dbh_m\n1,2,0.3\n", "bom.csv").stems.size(), 1u);
  EXPECT_THROW(read_stem_map("/nonexistent/plot.csv"), core::InputError);
}

// As R's write.csv, spreadsheets and other inventories write them.
TEST(StemMap, QuotedFieldsLineEndsAndMissingHeights) {
  // R: quoted names, a quoted row-name column first, NA for a missing height.
  const StemMap r = parse_stem_map(
      "\"\",\"x_m\",\"y_m\",\"dbh_m\",\"height_m\",\"species\"\n"
      "\"1\",1.5,2,0.3,NA,\"Pinus, elliottii\"\n"
      "\"2\",\"4\",5,0.2,0,\"say \"\"oak\"\"\"\n",
      "r.csv");
  ASSERT_EQ(r.stems.size(), 2u);
  EXPECT_EQ(r.stems[0].xy_m, Vec2(1.5, 2));
  EXPECT_DOUBLE_EQ(r.stems[0].height_m, 0);  // NA: from the allometry
  EXPECT_EQ(r.stems[1].xy_m, Vec2(4, 5));
  EXPECT_DOUBLE_EQ(r.stems[1].height_m, 0);  // 0: from the allometry too
  // Upper-case names; CR-only and CRLF line ends; a trailing empty field on every line.
  for (const std::string text :
       {"X_M,Y_M,DBH_M\r1,2,0.3\r3,4,0.2\r", "x_m,y_m,dbh_m,\r\n1,2,0.3,\r\n3,4,0.2,\r\n"}) {
    const StemMap m = parse_stem_map(text, "p.csv");
    ASSERT_EQ(m.stems.size(), 2u) << text;
    EXPECT_EQ(m.stems[1].xy_m, Vec2(3, 4)) << text;
  }
  // Semicolons (with decimal commas) and tabs, as the header shows them.
  const StemMap semi = parse_stem_map("x_m;y_m;dbh_m\n1,5;2;0,3\n", "eu.csv");
  ASSERT_EQ(semi.stems.size(), 1u);
  EXPECT_EQ(semi.stems[0].xy_m, Vec2(1.5, 2));
  EXPECT_DOUBLE_EQ(semi.stems[0].dbh_m, 0.3);
  const StemMap tab = parse_stem_map("x_m\ty_m\tdbh_m\n1.5\t2\t0.3\n", "tab.tsv");
  ASSERT_EQ(tab.stems.size(), 1u);
  EXPECT_EQ(tab.stems[0].xy_m, Vec2(1.5, 2));
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n\"1,2,0.3\n"),
            "plot.csv:2: a quote (\") opens a field that the line does not close");
}

TEST(StemMap, WhatCannotBeReadSafelyIsRefused) {
  // A decimal comma leaves more fields than the header names.
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,5,2,0,3\n"),
            "plot.csv:2: 5 fields, header has 3 (a decimal comma? separate the fields by ';' "
            "then)");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m,DBH_M\n1,2,0.3,0.9\n"),
            "plot.csv:1: column 'dbh_m' twice in the header (fields 3 and 4)");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n0x10,2,0.3\n"),
            "plot.csv:2: column 'x_m' is not a number: '0x10'");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,\n"),
            "plot.csv:2: no value in column 'dbh_m': every stem needs x_m, y_m and dbh_m; give it "
            "one or remove the line");
  // R's missing value, in a required column: a stem there has no diameter (a dead tree's).
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0.3\n4,5,NA\n"),
            "plot.csv:3: no value in column 'dbh_m' ('NA'): every stem needs x_m, y_m and dbh_m; "
            "give it one or remove the line");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n# none\n"), "plot.csv: no trees: a header and no stem line");
  // Stems that merge into a trunk beyond the range of diameters.
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n10,0,9.5\n10,0,9.5\n10,0.05,9.5\n"),
            "plot.csv: lines 2+3+4: 3 stems within 0.1 m of one another, merged into one tree: "
            "dbh_m = 16.4545: must be in (0, 10] m (world.stem_map.merge_within_m)");
}

TEST(StemMap, AWarningNamesAtMostEightLinesOfAGroup) {
  std::ostringstream csv;
  csv << "x_m,y_m,dbh_m\n";
  for (int i = 0; i < 30; ++i) csv << 0.05 * i << ",0,0.01\n";  // a chain, 5 cm apart
  const StemMap map = parse_stem_map(csv.str(), "chain.csv");
  ASSERT_EQ(map.stems.size(), 1u);
  ASSERT_EQ(map.warnings.size(), 1u);
  EXPECT_NE(map.warnings[0].find("lines 2+3+4+5+6+7+8+9+22 more"), std::string::npos)
      << map.warnings[0];
}

TEST(StemMap, MergesExactDuplicatesIntoOneMultiStemTree) {
  // Lines 3 and 4 are two stems of one tree at one position; line 5 stands apart.
  const StemMap map = parse_stem_map(
      "x_m,y_m,dbh_m,height_m\n15.28,44.26,0.3,12\n15.28,44.26,0.4,20\n20,40,0.25,\n", "plot.csv");
  ASSERT_EQ(map.stems.size(), 2u);
  EXPECT_NEAR(map.stems[0].dbh_m, 0.5, 1e-12);  // sqrt(0.3^2 + 0.4^2)
  EXPECT_NEAR((map.stems[0].xy_m - Vec2(15.28, 44.26)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(map.stems[0].height_m, 20);  // the taller
  EXPECT_EQ(map.stems[0].id, 1u);
  EXPECT_EQ(map.stems[1].id, 2u);
  EXPECT_EQ(map.stems[1].xy_m, Vec2(20, 40));
  EXPECT_DOUBLE_EQ(map.stems[1].dbh_m, 0.25);
  ASSERT_EQ(map.warnings.size(), 1u);
  EXPECT_EQ(map.warnings[0],
            "plot.csv: merged 2 stems into 1 tree (within 0.1 m, world.stem_map.merge_within_m): "
            "lines 2+3");
}

TEST(StemMap, MergesNearDuplicatesAtTheirBasalAreaWeightedMean) {
  // 0.05 m apart, dbh 0.3 and 0.1: weights 9 and 1.
  const StemMap map =
      parse_stem_map("x_m,y_m,dbh_m\n10,5,0.3\n10.05,5,0.1\n# far\n30,5,0.2\n", "near.csv");
  ASSERT_EQ(map.stems.size(), 2u);
  EXPECT_NEAR(map.stems[0].dbh_m, std::sqrt(0.1), 1e-12);
  EXPECT_NEAR(map.stems[0].xy_m.x(), 10.005, 1e-9);
  EXPECT_NEAR(map.stems[0].xy_m.y(), 5, 1e-12);
  EXPECT_DOUBLE_EQ(map.stems[0].height_m, 0);  // no height given: from the allometry
  ASSERT_EQ(map.warnings.size(), 1u);
  EXPECT_NE(map.warnings[0].find("near.csv: merged 2 stems into 1 tree (within 0.1 m"),
            std::string::npos);
  EXPECT_NE(map.warnings[0].find("lines 2+3"), std::string::npos);
}

TEST(StemMap, FeetRoundedPositionsMergeWhereTheyCoincide) {
  // An inventory in whole feet (0.3048 m): the stems of lines 3 and 5 round to one point,
  // the neighbours one foot away stay trees of their own.
  const double ft = 0.3048;
  std::ostringstream csv;
  csv.precision(17);
  csv << "x_m,y_m,dbh_m\n"
      << 10 * ft << "," << 20 * ft << ",0.2\n"   // line 2
      << 11 * ft << "," << 20 * ft << ",0.3\n"   // line 3
      << 10 * ft << "," << 21 * ft << ",0.2\n"   // line 4
      << 11 * ft << "," << 20 * ft << ",0.4\n";  // line 5
  const StemMap map = parse_stem_map(csv.str(), "feet.csv");
  ASSERT_EQ(map.stems.size(), 3u);
  EXPECT_NEAR(map.stems[1].dbh_m, 0.5, 1e-12);
  EXPECT_NEAR((map.stems[1].xy_m - Vec2(11 * ft, 20 * ft)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(map.stems[0].dbh_m, 0.2);
  EXPECT_DOUBLE_EQ(map.stems[2].dbh_m, 0.2);
  ASSERT_EQ(map.warnings.size(), 1u);
  EXPECT_NE(map.warnings[0].find("merged 2 stems into 1 tree"), std::string::npos);
  EXPECT_NE(map.warnings[0].find("lines 3+5"), std::string::npos);
}

TEST(StemMap, ClumpOfThreeAndTwoPairsAreNamedInOneWarning) {
  const StemMap map = parse_stem_map(
      "x_m,y_m,dbh_m,height_m\n"
      "0,0,0.2,10\n"     // 2: clump
      "5,5,0.3,\n"       // 3: pair A
      "0.03,0,0.2,14\n"  // 4: clump
      "5,5,0.4,\n"       // 5: pair A
      "0,0.04,0.2,12\n"  // 6: clump
      "8,8,0.1,\n"       // 7: alone
      "9,9,0.1,\n"       // 8: pair B
      "9.0,9.1,0.1,\n",  // 9: pair B, 0.1 m apart: within
      "clump.csv");
  ASSERT_EQ(map.stems.size(), 4u);
  EXPECT_NEAR(map.stems[0].dbh_m, std::sqrt(3 * 0.04), 1e-12);
  EXPECT_NEAR(map.stems[0].xy_m.x(), 0.01, 1e-12);
  EXPECT_NEAR(map.stems[0].xy_m.y(), 0.04 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(map.stems[0].height_m, 14);
  EXPECT_NEAR(map.stems[1].dbh_m, 0.5, 1e-12);
  EXPECT_EQ(map.stems[2].xy_m, Vec2(8, 8));
  EXPECT_NEAR(map.stems[3].dbh_m, 0.1 * std::sqrt(2.0), 1e-12);
  ASSERT_EQ(map.warnings.size(), 1u);
  EXPECT_EQ(map.warnings[0],
            "clump.csv: merged 7 stems into 3 trees (within 0.1 m, "
            "world.stem_map.merge_within_m): lines 2+4+6, 3+5, 8+9");
}

TEST(StemMap, StemsFartherApartThanTheToleranceStaySeparate) {
  const StemMap map =
      parse_stem_map("x_m,y_m,dbh_m\n0,0,0.2\n0.11,0,0.2\n0,-0.11,0.2\n-0.08,0.08,0.2\n", "p");
  EXPECT_EQ(map.stems.size(), 4u);
  EXPECT_TRUE(map.warnings.empty());
  StemMapOptions wide;
  wide.merge_within_m = 0.2;  // now these three are one tree
  EXPECT_EQ(
      parse_stem_map("x_m,y_m,dbh_m\n0,0,0.2\n0.11,0,0.2\n0,-0.11,0.2\n", "p", wide).stems.size(),
      1u);
  StemMapOptions exact;
  exact.merge_within_m = 0;  // only stems at one position
  const StemMap e = parse_stem_map("x_m,y_m,dbh_m\n0,0,0.2\n0,0,0.2\n0.001,0,0.2\n", "p", exact);
  EXPECT_EQ(e.stems.size(), 2u);
}

TEST(StemMap, StrictModeRefusesWithTheLine) {
  StemMapOptions strict;
  strict.strict = true;
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0.3\n# x\n1.000,2.00,0.4\n", strict),
            "plot.csv:4: two trees at one position (1.000, 2.00): also on line 2 (strict: stems "
            "within 0.1 m are refused, not merged)");
  EXPECT_NE(error_of("x_m,y_m,dbh_m\n1,2,0.3\n5,5,0.3\n1.05,2,0.4\n", strict)
                .find("plot.csv:4: two trees at one position (1.05, 2): also on line 2"),
            std::string::npos);
  EXPECT_EQ(parse_stem_map("x_m,y_m,dbh_m\n1,2,0.3\n1.2,2,0.4\n", "p", strict).stems.size(), 2u);
}

TEST(StemMap, OptionsAreValidated) {
  StemMapOptions bad;
  bad.merge_within_m = -0.1;
  EXPECT_THROW(parse_stem_map("x_m,y_m,dbh_m\n1,2,0.3\n", "p", bad), core::ConfigError);
}

TEST(StemMap, LongWarningsNameTwentyGroupsAndCountTheRest) {
  std::ostringstream csv;
  csv << "x_m,y_m,dbh_m\n";
  for (int i = 0; i < 25; ++i) csv << i << ",0,0.2\n" << i << ",0,0.2\n";
  const StemMap map = parse_stem_map(csv.str(), "many.csv");
  EXPECT_EQ(map.stems.size(), 25u);
  ASSERT_EQ(map.warnings.size(), 1u);
  EXPECT_NE(map.warnings[0].find("merged 50 stems into 25 trees"), std::string::npos);
  EXPECT_NE(map.warnings[0].find("40+41 and 5 more"), std::string::npos) << map.warnings[0];
}

}  // namespace
}  // namespace thicket::world
