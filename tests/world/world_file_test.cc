#include "thicket/world/world_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "thicket/core/errors.h"
#include "thicket/world/streaming_forest.h"

namespace thicket::world {
namespace {

namespace fs = std::filesystem;

WorldSpec sample_spec() {
  WorldSpec spec;
  spec.seed = 77;
  spec.source = "test";
  spec.extent = {0, -10, 40, 10};
  spec.ground.undulation_m = 0.3;
  spec.tree_shape.branches_max = 4;
  spec.stems = ForestGenerator(ForestGeneratorOptions{}, 77).stems_in(spec.extent);
  return spec;
}

void expect_same_forest(const Forest& a, const Forest& b) {
  ASSERT_EQ(a.primitives().size(), b.primitives().size());
  for (std::size_t i = 0; i < a.primitives().size(); ++i) {
    const auto& p = a.primitives()[i];
    const auto& q = b.primitives()[i];
    EXPECT_EQ(p.kind, q.kind);
    EXPECT_NEAR((p.cylinder.a - q.cylinder.a).norm() + (p.cylinder.b - q.cylinder.b).norm() +
                    (p.sphere.center - q.sphere.center).norm(),
                0, 1e-6);
  }
}

TEST(WorldFile, RoundTripRegrowsTheSameForest) {
  const WorldSpec spec = sample_spec();
  const auto path = (fs::temp_directory_path() / "thicket_world_rt.yml").string();
  write_world_file(path, spec);
  const WorldSpec back = read_world_file(path);
  EXPECT_EQ(back.seed, spec.seed);
  EXPECT_EQ(back.stems.size(), spec.stems.size());
  EXPECT_DOUBLE_EQ(back.ground.undulation_m, 0.3);
  EXPECT_EQ(back.tree_shape.branches_max, 4);
  expect_same_forest(build_forest(spec), build_forest(back));
}

TEST(WorldFile, QuotesAndBackslashesInTheSourceSurvive) {
  WorldSpec spec = sample_spec();
  spec.source = "stem map C:\\plots\\\"north\".csv";
  const auto path = (fs::temp_directory_path() / "thicket_world_quote.yml").string();
  write_world_file(path, spec);
  EXPECT_EQ(read_world_file(path).source, spec.source);
}

TEST(WorldFile, GivenHeightsGrowTheSameTrees) {
  WorldSpec spec = sample_spec();
  const Forest grown = build_forest(spec);
  for (std::size_t i = 0; i < spec.stems.size(); ++i)
    spec.stems[i].height_m = grown.trees()[i].stem.height_m;
  expect_same_forest(grown, build_forest(spec));
}

// A plot in UTM coordinates moves by whole kilometres near the origin; a local one stays.
TEST(WorldFile, FarCoordinatesMoveNearTheOrigin) {
  WorldSpec local = sample_spec();
  WorldSpec kept = local;
  EXPECT_TRUE(shift_near_origin(kept).isZero());
  EXPECT_EQ(kept.stems.front().xy_m, local.stems.front().xy_m);
  for (const Vec2& far : {Vec2(500000, 3400000), Vec2(-512345.5, 0), Vec2(0, 9.3e6)}) {
    WorldSpec spec = local;
    for (Stem& s : spec.stems) s.xy_m += far;
    spec.extent = stems_extent(spec.stems);
    const Vec2 d = shift_near_origin(spec);
    for (int a = 0; a < 2; ++a) {
      EXPECT_EQ(std::fmod(d[a], 1000.0), 0.0) << far.transpose();
      const double lo = a == 0 ? spec.extent.min_x : spec.extent.min_y;
      const double hi = a == 0 ? spec.extent.max_x : spec.extent.max_y;
      EXPECT_LE(std::max(std::abs(lo), std::abs(hi)), kNearOriginM) << far.transpose();
      if (std::abs(far[a]) > kNearOriginM) {
        EXPECT_GE(lo, 0.0) << far.transpose();
        EXPECT_LT(lo, 1000.0) << far.transpose();
      } else {
        EXPECT_EQ(d[a], 0.0) << far.transpose();
      }
    }
    ASSERT_EQ(spec.stems.size(), local.stems.size());
    for (std::size_t i = 0; i < spec.stems.size(); ++i) {
      EXPECT_EQ(spec.stems[i].id, local.stems[i].id);
      EXPECT_EQ(spec.stems[i].dbh_m, local.stems[i].dbh_m);
      EXPECT_NEAR((spec.stems[i].xy_m - d - far - local.stems[i].xy_m).norm(), 0.0, 1e-6);
    }
  }
}

TEST(WorldFile, BadFilesNameTheLine) {
  const auto dir = fs::temp_directory_path();
  auto error_of = [&](const std::string& text) {
    const auto p = (dir / "thicket_bad_world.yml").string();
    std::ofstream(p) << text;
    try {
      read_world_file(p);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("format: 1\nseed: 1\nstemz: []\n").find(":3: unknown key 'stemz'"),
            std::string::npos);
  EXPECT_NE(error_of("format: 1\nstems:\n  - [1, 0, 0, 0.3]\n").find(":3: a stem is"),
            std::string::npos);
  EXPECT_NE(error_of("format: 1\nstems:\n  - [1, 0, 0, -0.3, 0]\n")
                .find("dbh_m = -0.3: must be in (0, 10] m"),
            std::string::npos);
  EXPECT_NE(error_of("format: 1\nground:\n  wobble_m: 1\nstems: []\n").find("ground.wobble_m"),
            std::string::npos);
  EXPECT_NE(error_of("format: 2\nstems: []\n").find("format must be 1"), std::string::npos);
  EXPECT_NE(error_of("format: 1\nstems:\n  - [1, 1e300, 0, 0.3, 0]\n")
                .find(":3: stem x_m = 1e+300: must be finite"),
            std::string::npos);
  EXPECT_NE(error_of("format: 1\nstems:\n  - [1, 0, 0, .nan, 0]\n").find("dbh_m = nan: must be"),
            std::string::npos);
  EXPECT_NE(
      error_of("format: 1\nstems:\n  - [1, 0, 0, 0.3, .inf]\n").find("height_m = inf: must be in"),
      std::string::npos);
  EXPECT_NE(
      error_of("format: 1\nstems:\n  - [1, 0, 0, 0.3, 0]\n  - [1, 5, 0, 0.3, 0]\n").find("repeats"),
      std::string::npos);
}

TEST(StreamingForest, ATreeIsTheSameInEveryWindow) {
  StreamingForest stream(StreamingForestOptions{}, ForestGeneratorOptions{}, TreeShapeOptions{},
                         GroundOptions{}, 3);
  const Forest& first = stream.around({0, 0});
  std::map<std::uint64_t, Cylinder> trunks;
  for (const auto& t : first.trees()) trunks[t.stem.id] = t.trunk;
  EXPECT_EQ(stream.rebuilds(), 1);
  stream.around({10, 5});  // still inside the margin
  EXPECT_EQ(stream.rebuilds(), 1);
  const Forest& second = stream.around({70, 0});
  EXPECT_EQ(stream.rebuilds(), 2);
  int shared = 0;
  for (const auto& t : second.trees()) {
    auto it = trunks.find(t.stem.id);
    if (it == trunks.end()) continue;
    ++shared;
    EXPECT_EQ(it->second.a, t.trunk.a);
    EXPECT_EQ(it->second.b, t.trunk.b);
  }
  EXPECT_GT(shared, 100);
  // Far ahead, the forest goes on at the same density.
  const Forest& far = stream.around({5000, 0});
  EXPECT_NEAR(far.trees().size() / (160.0 * 160.0) * 36, 1.0, 0.1);
}

}  // namespace
}  // namespace thicket::world
