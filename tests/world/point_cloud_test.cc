#include "thicket/world/point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>

#include "../support/scratch_dir.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::world {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir() / name; }

std::vector<Vec3> random_points(int n, double half_side_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-half_side_m, half_side_m), h(0.0, 5.0);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) out.emplace_back(u(rng), u(rng), h(rng));
  return out;
}

// An example cloud: a scan of a vertical trunk of radius r at (x, y), 1 cm apart around and up.
std::vector<Vec3> scanned_trunk(const Vec2& xy, double r, double z0, double z1) {
  std::vector<Vec3> out;
  const int around = static_cast<int>(2 * core::kPi * r / 0.01);
  for (double z = z0; z <= z1; z += 0.01) {
    for (int k = 0; k < around; ++k) {
      const double a = 2 * core::kPi * k / around;
      out.emplace_back(xy.x() + r * std::cos(a), xy.y() + r * std::sin(a), z);
    }
  }
  return out;
}

std::string ply_error_of(const std::string& bytes) {
  try {
    parse_ply_points(bytes, "cloud.ply");
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

template <typename T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

TEST(PlyPoints, RoundTripsAsciiAndBinaryFloatAndDouble) {
  const auto points = random_points(500, 50.0, 7);
  for (const PlyFormat format : {PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian}) {
    for (const bool doubles : {false, true}) {
      const auto path = scratch("round_trip.ply").string();
      write_ply_points(path, points, format, doubles);
      const PointCloud cloud = read_ply_points(path);
      ASSERT_EQ(cloud.points.size(), points.size());
      for (std::size_t i = 0; i < points.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
          const double expected = doubles ? points[i][a] : static_cast<float>(points[i][a]);
          ASSERT_EQ(cloud.points[i][a], expected) << i << " " << a << " doubles " << doubles;
        }
      }
    }
  }
}

TEST(PlyPoints, SkipsOtherElementsAndProperties) {
  const std::string ascii =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info scanner\r\n"
      "element camera 1\r\nproperty float fx\r\nproperty list uchar int ids\r\n"
      "element vertex 2\r\nproperty uchar red\r\nproperty double x\r\nproperty float y\r\n"
      "property list uchar float normals\r\nproperty float z\r\n"
      "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n"
      "500 2 7 8\r\n"
      "255 1.5 -2 3 0 0 1 0.25\r\n\r\n"
      "9 4 5 1 0.5 6\r\n"
      "3 0 1 2\r\n";
  const PointCloud a = parse_ply_points(ascii, "a.ply");
  ASSERT_EQ(a.points.size(), 2u);
  EXPECT_EQ(a.points[0], Vec3(1.5, -2, 0.25));
  EXPECT_EQ(a.points[1], Vec3(4, 5, 6));

  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement camera 1\nproperty short id\n"
      "element vertex 2\nproperty float z\nproperty list uchar int ids\nproperty uchar red\n"
      "property double y\nproperty float x\nend_header\n";
  put<std::int16_t>(bin, 3);
  put<float>(bin, 1.25f), put<std::uint8_t>(bin, 2), put<std::int32_t>(bin, 9),
      put<std::int32_t>(bin, 9), put<std::uint8_t>(bin, 200), put<double>(bin, -3.5),
      put<float>(bin, 7.f);
  put<float>(bin, 2.f), put<std::uint8_t>(bin, 0), put<std::uint8_t>(bin, 1), put<double>(bin, 0.1),
      put<float>(bin, 8.f);
  const PointCloud b = parse_ply_points(bin, "b.ply");
  ASSERT_EQ(b.points.size(), 2u);
  EXPECT_EQ(b.points[0], Vec3(7, -3.5, 1.25));
  EXPECT_EQ(b.points[1], Vec3(8, 0.1, 2));
}

TEST(PlyPoints, EachErrorNamesTheFileAndWhatIsWrong) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  EXPECT_EQ(ply_error_of("solid cube\n"),
            "cloud.ply: not a PLY file (its first line is not 'ply')");
  EXPECT_EQ(ply_error_of(""), "cloud.ply: not a PLY file (its first line is not 'ply')");
  EXPECT_EQ(ply_error_of(head + xyz), "cloud.ply: PLY header has no end_header line");
  EXPECT_EQ(ply_error_of("ply\nelement vertex 1\n" + xyz + "end_header\n1 2 3\n"),
            "cloud.ply: PLY header has no format line");
  EXPECT_EQ(
      ply_error_of("ply\nformat binary_big_endian 1.0\nelement vertex 1\n" + xyz + "end_header\n"),
      "cloud.ply:2: format binary_big_endian is not supported (ascii or "
      "binary_little_endian)");
  EXPECT_EQ(ply_error_of("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int v\n"
                         "end_header\n"),
            "cloud.ply: PLY has no vertex element");
  EXPECT_EQ(ply_error_of(head + "property float x\nproperty float y\nend_header\n1 2\n3 4\n"),
            "cloud.ply: PLY vertex element has no property 'z'");
  EXPECT_EQ(ply_error_of(head + "property int x\nproperty float y\nproperty float z\nend_header\n"),
            "cloud.ply: PLY vertex property 'x' must be float or double");
  EXPECT_EQ(ply_error_of(head + "property half x\n" + xyz + "end_header\n"),
            "cloud.ply:4: property x: unknown type 'half'");
  EXPECT_EQ(ply_error_of(head + xyz + "end_header\n1 2 3\n"),
            "cloud.ply: PLY data is truncated: vertex 1 of 2 is missing");
  EXPECT_EQ(ply_error_of(head + xyz + "end_header\n1 2 3\n4 five 6\n"),
            "cloud.ply:9: vertex 1: 'five' is not a number");
  EXPECT_EQ(ply_error_of(head + xyz + "end_header\n1 2 3\n4 5\n"),
            "cloud.ply:9: vertex 1: has 2 values, too few for its properties");
  EXPECT_EQ(ply_error_of(head + xyz + "end_header\n1 2 3 4\n4 5 6\n"),
            "cloud.ply:8: vertex 0: has 4 values, expected 3");
  EXPECT_EQ(ply_error_of("ply\nformat ascii 1.0\nelement vertex -1\n" + xyz + "end_header\n"),
            "cloud.ply:3: element vertex: bad count '-1'");
  EXPECT_EQ(ply_error_of("ply\nformat ascii 1.0\nvertices 3\nend_header\n"),
            "cloud.ply:3: unknown header line 'vertices 3'");

  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\n" + xyz + "end_header\n";
  put<float>(bin, 1.f), put<float>(bin, 2.f), put<float>(bin, 3.f), put<float>(bin, 4.f);
  EXPECT_EQ(ply_error_of(bin),
            "cloud.ply: PLY data is truncated: vertex 1 of 2 ends past the end of the file");
  std::string huge =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n" + xyz + "end_header\n";
  EXPECT_NE(ply_error_of(huge).find("PLY data is truncated"), std::string::npos);
  // Non-finite coordinates are refused, ascii or binary, naming the vertex.
  EXPECT_EQ(ply_error_of(head + xyz + "end_header\n1 2 3\n0 nan 1\n"),
            "cloud.ply: PLY vertex 1: a coordinate is not finite (0 nan 1); drop invalid points "
            "before importing");
  std::string inf =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\n" + xyz + "end_header\n";
  put<float>(inf, 1.f), put<float>(inf, std::numeric_limits<float>::infinity()),
      put<float>(inf, 3.f);
  EXPECT_NE(ply_error_of(inf).find("PLY vertex 0: a coordinate is not finite (1 inf 3)"),
            std::string::npos);
  if (std::filesystem::exists("/dev/full")) {
    try {
      write_ply_points("/dev/full", random_points(100000, 5.0, 3), PlyFormat::kAscii);
      ADD_FAILURE() << "a PLY file was written to a full device";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full: write failed"), std::string::npos);
    }
  }

  try {
    read_ply_points("/nonexistent/cloud.ply");
    ADD_FAILURE() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/cloud.ply: cannot open the PLY file");
  }
}

TEST(PointObstacles, ARayHitsThePointWhereExpected) {
  const Forest f = point_obstacle_forest({Vec3(5, 0, 1.5), Vec3(5, 3, 1.5)});
  ASSERT_EQ(f.trees().size(), 2u);
  const auto hit = f.ray_cast({Vec3(0, 0, 1.5), Vec3::UnitX()}, 20.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, 4.95, 1e-9);  // the cylinder's side, radius 0.05
  EXPECT_EQ(hit->kind, ObstacleKind::kTrunk);
  EXPECT_EQ(hit->obstacle_id, f.trees()[0].stem.id);
  // Over the point's top (z 1.55) the ray goes on to the ground or the sky.
  const auto over = f.ray_cast({Vec3(0, 0, 1.6), Vec3::UnitX()}, 20.0);
  EXPECT_FALSE(over);
  // Sphere collisions and distances find it too.
  const auto contact = f.sphere_collision(Vec3(5, 0.3, 1.5), 0.3);
  ASSERT_TRUE(contact);
  EXPECT_NEAR(contact->penetration_m, 0.05, 1e-9);
  EXPECT_FALSE(f.sphere_collision(Vec3(5, 0.36, 1.5), 0.3));
  const auto near = f.nearest(Vec3(5, 1, 1.5), 5.0);
  EXPECT_NEAR(near.distance_m, 0.95, 1e-9);
}

TEST(PointObstacles, IndexAgreesWithBruteForceOnARandomCloud) {
  const Forest f = point_obstacle_forest(random_points(5000, 20.0, 11));
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-20, 20), h(0.5, 4.5), a(-core::kPi, core::kPi);
  int hits = 0;
  for (int i = 0; i < 600; ++i) {
    const Vec3 o(u(rng), u(rng), h(rng));
    const double yaw = a(rng), pitch = 0.1 * a(rng);
    const Vec3 d(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), std::sin(pitch));
    const auto fast = f.ray_cast({o, d}, 30.0, {false, true});
    const auto slow = f.ray_cast_brute({o, d}, 30.0, {false, true});
    ASSERT_EQ(fast.has_value(), slow.has_value()) << i;
    if (fast) {
      ++hits;
      EXPECT_NEAR(fast->distance_m, slow->distance_m, 1e-9);
      EXPECT_EQ(fast->obstacle_id, slow->obstacle_id);
    }
    const auto c_fast = f.sphere_collision(o, 1.0), c_slow = f.sphere_collision_brute(o, 1.0);
    ASSERT_EQ(c_fast.has_value(), c_slow.has_value()) << i;
    if (c_fast) {
      EXPECT_NEAR(c_fast->penetration_m, c_slow->penetration_m, 1e-12);
    }
    const double brute_m = f.nearest_brute(o).distance_m;
    const double fast_m = f.nearest(o, 3.0).distance_m;
    if (brute_m <= 3.0) {
      EXPECT_NEAR(fast_m, brute_m, 1e-12) << i;
    } else {
      EXPECT_TRUE(std::isinf(fast_m)) << i;
    }
  }
  EXPECT_GT(hits, 30) << hits;  // the rays do meet points
}

TEST(PointObstacles, AScannedTrunkStopsRaysAtItsSurface) {
  const auto scan = scanned_trunk(Vec2(6, 0), 0.3, 0.0, 3.0);
  PointObstacleOptions opts;
  const Forest f = point_obstacle_forest(scan, opts);
  EXPECT_LT(f.trees().size(), scan.size() / 2);  // 1 cm points merged in 5 cm cubes
  for (double y : {-0.2, 0.0, 0.2}) {
    const auto hit = f.ray_cast({Vec3(0, y, 1.5), Vec3::UnitX()}, 20.0);
    ASSERT_TRUE(hit) << y;
    // The envelope of the points' discs: a circle of radius 0.3 + radius_m; merged points leave
    // notches in it no deeper than a merge cube's diagonal.
    const double envelope = 6 - std::sqrt(std::pow(0.3 + opts.radius_m, 2) - y * y);
    EXPECT_GE(hit->distance_m, envelope - 1e-9) << y;
    EXPECT_LE(hit->distance_m, envelope + opts.merge_m * std::sqrt(3.0)) << y;
  }
  EXPECT_FALSE(f.ray_cast({Vec3(0, 0.5, 1.5), Vec3::UnitX()}, 20.0, {false, true}));
  // The scan spans two columns in x and y at most 0.5 m wide: 2 x 2 obstacles.
  std::set<std::uint64_t> ids;
  for (const auto& t : f.trees()) ids.insert(t.stem.id);
  EXPECT_EQ(ids.size(), 4u);
}

TEST(PointObstacles, ColumnsShareAnIdMergingAndGroundDrop) {
  PointObstacleOptions opts;
  const Forest f = point_obstacle_forest(
      {Vec3(0.1, 0.1, 1.0), Vec3(0.42, 0.12, 2.02), Vec3(0.43, 0.13, 2.03),  // one column, merged
       Vec3(0.6, 0.1, 1.0),                                                  // the next column
       Vec3(3.0, 3.0, 0.01)},                                                // ground
      opts);
  ASSERT_EQ(f.trees().size(), 3u);
  EXPECT_EQ(f.trees()[0].stem.id, f.trees()[1].stem.id);
  EXPECT_NE(f.trees()[0].stem.id, f.trees()[2].stem.id);
  EXPECT_NEAR((f.trees()[1].trunk.a - Vec3(0.42, 0.12, 1.97)).norm(), 0, 1e-12);  // first stays
  // The column's width: about its centroid (0.26, 0.11), reach |(0.16, 0.01)|, plus the radius.
  EXPECT_NEAR(f.trees()[0].stem.dbh_m, 2 * (std::hypot(0.16, 0.01) + 0.05), 1e-12);
  EXPECT_NEAR(f.trees()[2].stem.dbh_m, 0.1, 1e-12);
  opts.merge_m = 0;
  opts.min_z_m = -1;
  EXPECT_EQ(
      point_obstacle_forest({Vec3(0.42, 0.12, 2.02), Vec3(0.43, 0.13, 2.03), Vec3(3, 3, 0)}, opts)
          .trees()
          .size(),
      3u);
}

TEST(PointObstacles, ExtentAndBadOptions) {
  const Rect r = points_extent({Vec3(1, -2, 0), Vec3(-3, 4, 9), Vec3(0, 0, 0)});
  EXPECT_EQ(r.min_x, -3);
  EXPECT_EQ(r.min_y, -2);
  EXPECT_EQ(r.max_x, 1);
  EXPECT_EQ(r.max_y, 4);
  EXPECT_EQ(points_extent({}).area(), 0);
  EXPECT_TRUE(point_obstacle_forest({}).trees().empty());
  PointObstacleOptions bad;
  bad.radius_m = 0;
  EXPECT_THROW(point_obstacle_forest({Vec3(1, 1, 1)}, bad), core::InputError);
  bad = {};
  bad.column_m = -1;
  EXPECT_THROW(point_obstacle_forest({Vec3(1, 1, 1)}, bad), core::InputError);
}

TEST(PointObstacles, OptionsAreConfigurableAndChecked) {
  PointObstacleOptions opts;
  core::ConfigSchema schema;
  describe(schema, "world.point_obstacles", opts);
  schema.set("world.point_obstacles.column_m=1.5");
  EXPECT_EQ(opts.column_m, 1.5);
  schema.validate();
  EXPECT_THROW(schema.set("world.point_obstacles.radius_m=0"), core::ConfigError);
}

}  // namespace
}  // namespace thicket::world
