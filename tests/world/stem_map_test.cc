#include "thicket/world/stem_map.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "thicket/core/errors.h"

namespace thicket::world {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_stem_map(text, "plot.csv");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StemMap, ReadsTheLongleafPlot) {
  const auto path = std::filesystem::path(THICKET_DATA_DIR) / "stem-maps/longleaf.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no external data at " << path;
  const auto stems = read_stem_map(path.string());
  EXPECT_EQ(stems.size(), 584u);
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
      parse_stem_map("# c\nspecies,x_m,y_m,dbh_m,height_m\npine,1,2,0.3,18\noak,4,5,0.2,\n", "p");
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
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,-0.3\n"), "plot.csv:2: dbh_m must be positive, got -0.3");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0\n"), "plot.csv:2: dbh_m must be positive, got 0");
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1,2,0.3\n# x\n1.000,2.00,0.4\n"),
            "plot.csv:4: two trees at one position (1.000, 2.00): also on line 2");
  EXPECT_NE(error_of("# only a comment\n").find("no header"), std::string::npos);
  EXPECT_EQ(error_of("x_m,y_m,dbh_m\n1e300,2,0.3\n"),
            "plot.csv:2: column 'x_m' is out of range: 1e300");
  EXPECT_EQ(parse_stem_map("\xEF\xBB\xBFx_m,y_m,dbh_m\n1,2,0.3\n", "bom.csv").size(), 1u);
  EXPECT_THROW(read_stem_map("/nonexistent/plot.csv"), core::InputError);
}

}  // namespace
}  // namespace thicket::world
