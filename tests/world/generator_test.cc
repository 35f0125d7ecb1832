#include "thicket/world/generator.h"

#include <gtest/gtest.h>

#include <map>

#include "thicket/core/errors.h"
#include "thicket/world/ground.h"

namespace thicket::world {
namespace {

TEST(Generator, DensityWithinFivePercentAtBothClutterLevels) {
  for (double density : {1.0 / 36, 1.0 / 144}) {
    ForestGeneratorOptions o;
    o.density_per_m2 = density;
    const Rect area{-600, -600, 600, 600};
    const auto stems = ForestGenerator(o, 21).stems_in(area);
    const double measured = static_cast<double>(stems.size()) / area.area();
    EXPECT_NEAR(measured / density, 1.0, 0.05) << "asked " << density << " got " << measured;
  }
}

TEST(Generator, TrunksKeepTheirGapAndDiametersSpanThinAndLarge) {
  ForestGeneratorOptions o;
  const auto stems = ForestGenerator(o, 4).stems_in({0, 0, 150, 150});
  int thin = 0, large = 0;
  for (std::size_t i = 0; i < stems.size(); ++i) {
    thin += stems[i].dbh_m < 0.2;
    large += stems[i].dbh_m >= 0.4;
    EXPECT_LE(stems[i].dbh_m, o.dbh_max_m);
    for (std::size_t j = i + 1; j < stems.size(); ++j) {
      const double need = 0.5 * (stems[i].dbh_m + stems[j].dbh_m) + o.min_gap_m;
      EXPECT_GE((stems[i].xy_m - stems[j].xy_m).norm(), need - 1e-12);
    }
  }
  EXPECT_GT(thin, static_cast<int>(stems.size()) / 5);
  EXPECT_GT(large, static_cast<int>(stems.size()) / 10);
}

TEST(Generator, LazyTilesAgreeWhateverRectangleAsks) {
  const ForestGenerator g(ForestGeneratorOptions{}, 9);
  const auto whole = g.stems_in({0, 0, 64, 64});
  std::map<std::uint64_t, Vec2> by_id;
  for (const auto& s : whole) by_id[s.id] = s.xy_m;
  std::size_t count = 0;
  for (const Rect& part : {Rect{0, 0, 30, 64}, Rect{30, 0, 64, 40}, Rect{30, 40, 64, 64}}) {
    for (const auto& s : g.stems_in(part)) {
      ++count;
      ASSERT_TRUE(by_id.count(s.id)) << s.id;
      EXPECT_EQ(by_id[s.id], s.xy_m);
    }
  }
  EXPECT_EQ(count, whole.size());
  // Far away, forest goes on.
  EXPECT_GT(g.stems_in({100000, -50, 100100, 50}).size(), 200u);
}

TEST(Generator, SameSeedSameForestOtherSeedOther) {
  const auto a = ForestGenerator(ForestGeneratorOptions{}, 5).stems_in({0, 0, 50, 50});
  const auto b = ForestGenerator(ForestGeneratorOptions{}, 5).stems_in({0, 0, 50, 50});
  const auto c = ForestGenerator(ForestGeneratorOptions{}, 6).stems_in({0, 0, 50, 50});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].xy_m, b[i].xy_m);
    EXPECT_EQ(a[i].dbh_m, b[i].dbh_m);
  }
  ASSERT_FALSE(c.empty());
  EXPECT_NE(a[0].xy_m, c[0].xy_m);
}

TEST(WorldOptions, DefaultsAreValidAndDirectlyBuiltOptionsMeetTheConfigRules) {
  EXPECT_NO_THROW(ForestGenerator({}, 1));
  EXPECT_NO_THROW(Ground({}, 1));
  GroundOptions g;
  g.undulation_m = 1.0;
  g.wavelength_m = 10.0;  // slopes too steep
  try {
    Ground ground(g, 1);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "world.ground.undulation_m: must be at most wavelength_m / 20 (gentle slopes)");
  }
  ForestGeneratorOptions f;
  f.density_per_m2 = -1;
  EXPECT_THROW(ForestGenerator(f, 1), core::ConfigError);
}

}  // namespace
}  // namespace thicket::world
