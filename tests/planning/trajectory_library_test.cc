// Trajectory library: the model's roll-outs against closed-form arcs, the path distance
// against the analytic area between two lines, maximum-dispersion selection on a set with a
// known answer, and the YAML round trip.
#include "thicket/planning/trajectory_library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"

namespace thicket::planning {
namespace {

namespace fs = std::filesystem;

// A straight path from (x0, y0) along heading `yaw` of length L.
Trajectory line(double x0, double y0, double yaw, double length, int n = 11) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = length * i / (n - 1);
    t.samples.push_back({core::Vec3(x0 + s * std::cos(yaw), y0 + s * std::sin(yaw), 0), yaw, s});
  }
  return t;
}

TEST(TrajectoryLibrary, CandidatesAreTheModelsRollOuts) {
  TrajectoryLibraryOptions o;
  const std::vector<Trajectory> c = roll_out_candidates(o);
  ASSERT_EQ(c.size(), 2401u);
  EXPECT_EQ(o.candidate_count(), 2401);
  const double k_max = o.max_turn_rate_rad_s / o.speed_m_s;
  for (const Trajectory& t : c) {
    ASSERT_NEAR(t.length_m(), 5.0, 1e-12);
    ASSERT_EQ(t.turn_rates_rad_s.size(), 4u);
    for (std::size_t i = 1; i < t.samples.size(); ++i) {
      const double ds = t.samples[i].s_m - t.samples[i - 1].s_m;
      // Curvature bound: heading changes by at most k_max per metre; unit speed along s.
      ASSERT_LE(std::abs(t.samples[i].yaw_rad - t.samples[i - 1].yaw_rad), k_max * ds + 1e-12);
      ASSERT_LE((t.samples[i].p - t.samples[i - 1].p).norm(), ds + 1e-12);
      ASSERT_EQ(t.samples[i].p.z(), 0.0);
    }
  }
  // Candidate 1200 = digits 3333 in base 7: zero turn rate throughout, the straight path.
  EXPECT_NEAR((c[1200].samples.back().p - core::Vec3(5, 0, 0)).norm(), 0, 1e-12);
  // Candidate 2400 (6666): full left turn all along: an arc of radius v / w_max.
  const double R = 1.0 / k_max, phi = 5.0 * k_max;
  EXPECT_NEAR(
      (c[2400].samples.back().p - core::Vec3(R * std::sin(phi), R * (1 - std::cos(phi)), 0)).norm(),
      0, 1e-9);
  EXPECT_NEAR(c[2400].samples.back().yaw_rad, phi, 1e-12);
  // Candidate 0 mirrors it to the right.
  EXPECT_NEAR(c[0].samples.back().p.y(), -c[2400].samples.back().p.y(), 1e-12);
}

TEST(TrajectoryLibrary, ThreeDAddsClimbRates) {
  TrajectoryLibraryOptions o;
  o.three_d = true;
  o.turn_rate_values = 3;
  o.segments = 2;
  o.climb_rate_values = 3;
  o.max_climb_rate_m_s = 0.4;
  const std::vector<Trajectory> c = roll_out_candidates(o);
  ASSERT_EQ(c.size(), 27u);
  // Climb rate index is the most significant: the last nine climb at 0.4 m/s for 2.5 s.
  EXPECT_NEAR(c.back().samples.back().p.z(), 0.4 * 5.0 / 2.0, 1e-12);
  EXPECT_NEAR(c.front().samples.back().p.z(), -1.0, 1e-12);
  EXPECT_NEAR(c[13].samples.back().p.z(), 0.0, 1e-12);
}

TEST(TrajectoryLibrary, PathDistanceIsTheAreaBetweenPaths) {
  // Two lines from the origin at angle theta: |a(s) - b(s)| = 2 s sin(theta / 2), so the area
  // along arc length is L^2 sin(theta / 2) (linear in s: the trapezoid rule is exact).
  const double L = 5, theta = 0.3;
  EXPECT_NEAR(path_distance(line(0, 0, 0, L), line(0, 0, theta, L), 26),
              L * L * std::sin(theta / 2), 1e-12);
  // Parallel lines 2 m apart: 2 L.
  EXPECT_NEAR(path_distance(line(0, 0, 0, L), line(0, 2, 0, L), 7), 2 * L, 1e-12);
  EXPECT_EQ(path_distance(line(0, 0, 0, L), line(0, 0, 0, L), 7), 0.0);
}

TEST(TrajectoryLibrary, DispersionSelectionKnownAnswer) {
  // Parallel lines at lateral offsets; distance between two is |dy| L. From the straight one
  // (offset 0): farthest is 5; then -3 (3 from 0); then 2 (min(2, 3, 5)); then 1; then -1.
  const double L = 4;
  const std::vector<double> offsets{1, 0, -3, 2, 5, -1};
  std::vector<Trajectory> c;
  for (double y : offsets) c.push_back(line(0, y, 0, L));
  const DispersionSelection sel = select_max_dispersion(c, 6, 11);
  ASSERT_EQ(sel.picked.size(), 6u);
  const std::vector<int> want{1, 4, 2, 3, 0, 5};  // offsets 0, 5, -3, 2, 1, -1
  EXPECT_EQ(sel.picked, want);
  // Dispersion after each pick: the largest distance left to the kept set.
  const std::vector<double> disp{5 * L, 3 * L, 2 * L, 1 * L, 1 * L, 0};
  ASSERT_EQ(sel.dispersion.size(), disp.size());
  for (std::size_t i = 0; i < disp.size(); ++i) EXPECT_NEAR(sel.dispersion[i], disp[i], 1e-12) << i;
  // Fewer picks: a prefix of the same order.
  EXPECT_EQ(select_max_dispersion(c, 3, 11).picked, (std::vector<int>{1, 4, 2}));
}

TEST(TrajectoryLibrary, BuildsSeventyEightOfTwentyFourHundred) {
  const TrajectoryLibrary lib = TrajectoryLibrary::build({});
  ASSERT_EQ(lib.size(), 78u);
  ASSERT_EQ(lib.dispersion().size(), 78u);
  EXPECT_EQ(lib[0].candidate, 1200);  // the straight path first
  std::set<int> ids;
  for (const Trajectory& t : lib.trajectories()) ids.insert(t.candidate);
  EXPECT_EQ(ids.size(), 78u);
  for (std::size_t i = 1; i < lib.dispersion().size(); ++i) {
    EXPECT_LE(lib.dispersion()[i], lib.dispersion()[i - 1]);
  }
  // The second pick is as far as can be from straight: a full turn to one side.
  EXPECT_TRUE(lib[1].candidate == 0 || lib[1].candidate == 2400) << lib[1].candidate;
  EXPECT_LT(lib.dispersion().back(), 0.2 * lib.dispersion().front());
}

TEST(TrajectoryLibrary, SelectMustNotExceedCandidates) {
  TrajectoryLibraryOptions o;
  o.select = 2402;
  EXPECT_THROW(TrajectoryLibrary::build(o), core::InputError);
}

TEST(TrajectoryLibrary, YamlRoundTrip) {
  TrajectoryLibraryOptions o;
  o.select = 10;
  o.length_m = 4;
  const TrajectoryLibrary lib = TrajectoryLibrary::build(o);
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir);
  const std::string path = (dir / "lib.yml").string();
  lib.write_yaml(path);
  const TrajectoryLibrary back = TrajectoryLibrary::read_yaml(path);
  ASSERT_EQ(back.size(), lib.size());
  EXPECT_EQ(back.options().select, 10);
  EXPECT_EQ(back.options().length_m, 4);
  ASSERT_EQ(back.dispersion().size(), lib.dispersion().size());
  for (std::size_t i = 0; i < lib.size(); ++i) {
    EXPECT_NEAR(back.dispersion()[i], lib.dispersion()[i], 1e-6 * lib.dispersion()[0]);
    EXPECT_EQ(back[i].candidate, lib[i].candidate);
    EXPECT_EQ(back[i].turn_rates_rad_s.size(), lib[i].turn_rates_rad_s.size());
    ASSERT_EQ(back[i].samples.size(), lib[i].samples.size());
    for (std::size_t k = 0; k < lib[i].samples.size(); ++k) {
      EXPECT_NEAR((back[i].samples[k].p - lib[i].samples[k].p).norm(), 0, 1e-6);
      EXPECT_NEAR(back[i].samples[k].s_m, lib[i].samples[k].s_m, 1e-6);
    }
  }
}

TEST(TrajectoryLibrary, ReadRejectsMalformedFilesNamingThem) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir);
  const auto expect_error = [&](const std::string& name, const std::string& text,
                                const std::string& words) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    try {
      TrajectoryLibrary::read_yaml(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const core::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(words), std::string::npos) << msg;
    }
  };
  expect_error("missing.yml", "format: 1\n", "trajectories");
  expect_error("sample.yml", "format: 1\ntrajectories:\n  - samples:\n      - [0, 0, 0]\n",
               "[x_m, y_m, z_m, yaw_rad, s_m]");
  expect_error("order.yml",
               "format: 1\ntrajectories:\n  - samples: [[0,0,0,0,0],[1,0,0,0,1],[2,0,0,0,1]]\n",
               "increase");
  expect_error("key.yml", "format: 1\ntrajectorys: []\n", "unknown key");
  expect_error(
      "option.yml",
      "format: 1\noptions:\n  lenght_m: 5\ntrajectories:\n  - samples: [[0,0,0,0,0],[1,0,0,0,1]]\n",
      "options.lenght_m");
  EXPECT_THROW(TrajectoryLibrary::read_yaml((dir / "absent.yml").string()), core::InputError);
}

}  // namespace
}  // namespace thicket::planning
