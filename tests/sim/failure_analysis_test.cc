// Failure analysis on constructed collisions: hand-built forests, camera histories of known
// flights, and contacts from the forest's own sphere collision.
#include "thicket/sim/failure_analysis.h"

#include <gtest/gtest.h>

#include <cstring>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::sim {
namespace {

using core::Vec3;

constexpr double kRadiusM = 0.3;  // the vehicle's sphere
constexpr double kHeightM = 1.5;  // flight height

// An upright trunk of diameter dbh_m at (x, y).
world::Tree trunk(std::uint64_t id, double x, double y, double dbh_m) {
  world::Tree t;
  t.stem.id = id;
  t.stem.xy_m = {x, y};
  t.stem.dbh_m = dbh_m;
  t.trunk = world::Cylinder{Vec3(x, y, -0.3), Vec3(x, y, 12.0), 0.5 * dbh_m};
  return t;
}

world::Forest forest_of(std::vector<world::Tree> trees) {
  return world::Forest(std::move(trees), world::Ground{});
}

core::PinholeCamera crash_camera() {
  core::CameraOptions c;  // the default front camera: 320x240, 75 degrees, 10 cm ahead
  c.mount_xyz_m = {0.10, 0.0, 0.0};
  return core::PinholeCamera(c);
}

// Records the front camera at 5 Hz over [t0, t1] for a body at p(t) with yaw(t), level.
template <typename P, typename Y>
void fly_views(ViewHistory& h, const core::PinholeCamera& cam, double t0, double t1, P p, Y yaw) {
  for (int i = 0;; ++i) {
    const double t = t0 + 0.2 * i;
    if (t > t1 + 1e-9) break;
    const core::Pose T_world_body = core::pose_from_xyz_ypr(p(t), yaw(t), 0.0, 0.0);
    h.record(t, T_world_body * cam.T_body_camera());
  }
}

// The vehicle flying along +x on y = 0 at 2 m/s from x = 5 until its sphere overlaps the
// obstacle at x_contact: views up to then, and the contact there.
struct Crash {
  ViewHistory history;
  world::Contact contact;
  Vec3 p_world;
  double t_s;
};

Crash fly_straight_into(const world::Forest& f, const core::PinholeCamera& cam, double x_contact) {
  Crash c;
  auto p = [](double t) { return Vec3(5.0 + 2.0 * t, 0.0, kHeightM); };
  c.t_s = (x_contact - 5.0) / 2.0;
  fly_views(c.history, cam, 0.0, c.t_s, p, [](double) { return 0.0; });
  c.p_world = p(c.t_s);
  const auto contact = f.sphere_collision(c.p_world, kRadiusM);
  EXPECT_TRUE(contact.has_value());
  if (contact) c.contact = *contact;
  return c;
}

TEST(FailureAnalysis, ThickTrunkInFrontIsALargeTree) {
  const world::Forest f = forest_of({trunk(1, 10.0, 0.0, 0.40)});
  const auto cam = crash_camera();
  // Sphere touches the trunk's surface (x = 9.8) 5 cm deep.
  const Crash c = fly_straight_into(f, cam, 9.8 - kRadiusM + 0.05);
  EXPECT_EQ(c.contact.obstacle_id, 1u);
  EXPECT_EQ(c.contact.kind, world::ObstacleKind::kTrunk);
  EXPECT_EQ(classify_failure(f, cam, c.history, c.contact, c.p_world, c.t_s, {}),
            FailureKind::kLargeTree);
  // The same tree counts as thin when the threshold is above its diameter.
  FailureOptions o;
  o.large_dbh_m = 0.5;
  EXPECT_EQ(classify_failure(f, cam, c.history, c.contact, c.p_world, c.t_s, o),
            FailureKind::kThinTree);
}

TEST(FailureAnalysis, ThinTrunkInFrontIsAThinTree) {
  const world::Forest f = forest_of({trunk(2, 10.0, 0.0, 0.10)});
  const auto cam = crash_camera();
  const Crash c = fly_straight_into(f, cam, 9.95 - kRadiusM + 0.05);
  EXPECT_EQ(c.contact.obstacle_id, 2u);
  EXPECT_EQ(classify_failure(f, cam, c.history, c.contact, c.p_world, c.t_s, {}),
            FailureKind::kThinTree);
}

TEST(FailureAnalysis, BranchOrLeavesInFrontAreFoliage) {
  const auto cam = crash_camera();
  {
    // A thick tree beside the path whose branch reaches across it at flight height.
    world::Tree t = trunk(3, 10.0, 2.0, 0.40);
    t.branches.push_back(world::Cylinder{Vec3(10, 2, kHeightM), Vec3(10, -0.6, kHeightM), 0.025});
    const world::Forest f = forest_of({t});
    const Crash c = fly_straight_into(f, cam, 9.975 - kRadiusM + 0.05);
    EXPECT_EQ(c.contact.kind, world::ObstacleKind::kBranch);
    EXPECT_EQ(classify_failure(f, cam, c.history, c.contact, c.p_world, c.t_s, {}),
              FailureKind::kFoliage);
  }
  {
    // Low leaves on the path.
    world::Tree t = trunk(4, 10.0, 3.0, 0.40);
    t.foliage.push_back({world::Sphere{Vec3(10, 0, kHeightM), 0.4}, false});
    const world::Forest f = forest_of({t});
    const Crash c = fly_straight_into(f, cam, 9.6 - kRadiusM + 0.05);
    EXPECT_EQ(c.contact.kind, world::ObstacleKind::kFoliage);
    EXPECT_EQ(classify_failure(f, cam, c.history, c.contact, c.p_world, c.t_s, {}),
              FailureKind::kFoliage);
  }
}

TEST(FailureAnalysis, TrunkBesideTheVehicleNeverSeenIsNarrowFov) {
  // The vehicle slides sideways (+y) facing +x into a trunk on its left.
  const world::Forest f = forest_of({trunk(5, 0.0, 0.0, 0.40)});
  const auto cam = crash_camera();
  auto p = [](double t) { return Vec3(0.0, -2.45 + t, kHeightM); };
  const double t_hit = 2.0;  // centre at y = -0.45: 5 cm into the trunk
  const Vec3 q = p(t_hit);
  const auto contact = f.sphere_collision(q, kRadiusM);
  ASSERT_TRUE(contact.has_value());
  ViewHistory facing_x;
  fly_views(facing_x, cam, 0.0, t_hit, p, [](double) { return 0.0; });
  EXPECT_EQ(classify_failure(f, cam, facing_x, *contact, q, t_hit, {}), FailureKind::kNarrowFov);
  // Control: the same slide facing the trunk (yaw +90 degrees) saw it.
  ViewHistory facing_y;
  fly_views(facing_y, cam, 0.0, t_hit, p, [](double) { return core::kPi / 2; });
  EXPECT_EQ(classify_failure(f, cam, facing_y, *contact, q, t_hit, {}), FailureKind::kLargeTree);
  // No history at all: never seen.
  EXPECT_EQ(classify_failure(f, cam, ViewHistory{}, *contact, q, t_hit, {}),
            FailureKind::kNarrowFov);
}

TEST(FailureAnalysis, SeenOnlyThreeSecondsBeforeIsNarrowFov) {
  // Seen ahead at t <= 1 s; then the vehicle looks away (yaw -90 degrees) while it drifts
  // into the trunk at t = 4 s.
  const world::Forest f = forest_of({trunk(6, 10.0, 1.0, 0.40)});
  const auto cam = crash_camera();
  ViewHistory h(5.0);
  fly_views(
      h, cam, 0.0, 1.0, [](double) { return Vec3(6, 0, kHeightM); }, [](double) { return 0.0; });
  auto p = [](double t) {
    return Vec3(6.0 + (t - 1.2) * 4.0 / 2.8, 0.55 * (t - 1.2) / 2.8, kHeightM);
  };
  fly_views(h, cam, 1.2, 4.0, p, [](double) { return -core::kPi / 2; });
  const Vec3 q = p(4.0);
  const auto contact = f.sphere_collision(q, kRadiusM);
  ASSERT_TRUE(contact.has_value());
  EXPECT_EQ(contact->obstacle_id, 6u);
  const Vec3 hit = contact_point(f, *contact, q);
  EXPECT_TRUE(in_view(f, cam, h.views().front().T_world_camera, hit, 6, 10.0));
  EXPECT_EQ(classify_failure(f, cam, h, *contact, q, 4.0, {}), FailureKind::kNarrowFov);
  FailureOptions four_s;
  four_s.view_window_s = 4.0;
  EXPECT_EQ(classify_failure(f, cam, h, *contact, q, 4.0, four_s), FailureKind::kLargeTree);
  // A history kept for 2 s has forgotten the early views.
  ViewHistory short_h(2.0);
  for (const auto& v : h.views()) short_h.record(v.t_s, v.T_world_camera);
  EXPECT_EQ(classify_failure(f, cam, short_h, *contact, q, 4.0, four_s), FailureKind::kNarrowFov);
  EXPECT_GE(short_h.views().front().t_s, 2.0 - 1e-9);
}

TEST(FailureAnalysis, TrunkHiddenBehindAnotherIsNarrowFov) {
  const world::Tree hit_tree = trunk(7, 10.0, 0.0, 0.30);
  const auto cam = crash_camera();
  // Views from x = 2 to 5 on the axis; contact at the hit trunk's front face.
  ViewHistory h;
  fly_views(
      h, cam, 0.0, 1.5, [](double t) { return Vec3(2.0 + 2.0 * t, 0, kHeightM); },
      [](double) { return 0.0; });
  const Vec3 q(9.85 - kRadiusM + 0.05, 0.0, kHeightM);
  const double t_hit = 2.0;
  {
    const world::Forest f = forest_of({hit_tree, trunk(8, 7.0, 0.0, 0.80)});
    const auto contact = f.sphere_collision(q, kRadiusM);
    ASSERT_TRUE(contact.has_value());
    EXPECT_EQ(contact->obstacle_id, 7u);
    EXPECT_EQ(classify_failure(f, cam, h, *contact, q, t_hit, {}), FailureKind::kNarrowFov);
  }
  {
    // Without the trunk in between it was seen.
    const world::Forest f = forest_of({hit_tree});
    const auto contact = f.sphere_collision(q, kRadiusM);
    ASSERT_TRUE(contact.has_value());
    EXPECT_EQ(classify_failure(f, cam, h, *contact, q, t_hit, {}), FailureKind::kLargeTree);
  }
  {
    // A crown in between hides it in summer, not when trees are bare.
    world::Tree crown = trunk(9, 7.0, 4.0, 0.30);
    crown.foliage.push_back({world::Sphere{Vec3(7.0, 0.0, kHeightM), 0.6}, true});
    const world::Forest f = forest_of({hit_tree, crown});
    const auto contact = f.sphere_collision(q, kRadiusM);
    ASSERT_TRUE(contact.has_value());
    EXPECT_EQ(classify_failure(f, cam, h, *contact, q, t_hit, {}), FailureKind::kNarrowFov);
    world::RayFilter bare;
    bare.skip_crowns = true;
    EXPECT_EQ(classify_failure(f, cam, h, *contact, q, t_hit, {}, bare), FailureKind::kLargeTree);
  }
}

TEST(FailureAnalysis, ViewsOutOfRangeOrAfterTheContactDoNotCount) {
  const world::Forest f = forest_of({trunk(1, 10.0, 0.0, 0.40)});
  const auto cam = crash_camera();
  const Vec3 q(9.55, 0, kHeightM);
  const auto contact = f.sphere_collision(q, kRadiusM);
  ASSERT_TRUE(contact.has_value());
  // One view from 12 m away.
  ViewHistory far;
  far.record(1.0, core::pose_from_xyz_ypr(Vec3(-2.2, 0, kHeightM), 0, 0, 0) * cam.T_body_camera());
  EXPECT_EQ(classify_failure(f, cam, far, *contact, q, 2.0, {}), FailureKind::kNarrowFov);
  FailureOptions longer;
  longer.view_range_m = 15.0;
  EXPECT_EQ(classify_failure(f, cam, far, *contact, q, 2.0, longer), FailureKind::kLargeTree);
  // A view recorded after the contact's time.
  ViewHistory later;
  later.record(3.0, core::pose_from_xyz_ypr(Vec3(5, 0, kHeightM), 0, 0, 0) * cam.T_body_camera());
  EXPECT_EQ(classify_failure(f, cam, later, *contact, q, 2.0, {}), FailureKind::kNarrowFov);
  EXPECT_EQ(classify_failure(f, cam, later, *contact, q, 3.0, {}), FailureKind::kLargeTree);
}

TEST(FailureAnalysis, ContactPointIsOnTheSurfaceFacingTheVehicle) {
  world::Tree t = trunk(1, 10.0, 0.0, 0.40);
  t.foliage.push_back({world::Sphere{Vec3(10, 3, kHeightM), 0.4}, false});
  const world::Forest f = forest_of({t});
  world::Contact trunk_contact{1, world::ObstacleKind::kTrunk, 0.05};
  EXPECT_TRUE(contact_point(f, trunk_contact, Vec3(9.55, 0, 1.5)).isApprox(Vec3(9.8, 0, 1.5)));
  EXPECT_TRUE(contact_point(f, trunk_contact, Vec3(10, 0.45, 2)).isApprox(Vec3(10, 0.2, 2)));
  // The kind picks the part: the leaves' sphere, though the trunk is nearer.
  world::Contact leaves{1, world::ObstacleKind::kFoliage, 0.05};
  EXPECT_TRUE(contact_point(f, leaves, Vec3(10, 2.35, 1.5)).isApprox(Vec3(10, 2.6, 1.5)));
  // An id the forest does not hold: the centre itself.
  world::Contact unknown{99, world::ObstacleKind::kTrunk, 0.05};
  EXPECT_TRUE(contact_point(f, unknown, Vec3(1, 2, 3)).isApprox(Vec3(1, 2, 3)));
}

TEST(FailureAnalysis, ViewHistoryKeepsItsWindow) {
  ViewHistory h(2.0);
  for (int i = 0; i <= 50; ++i) h.record(0.1 * i, core::Pose::Identity());
  EXPECT_NEAR(h.views().front().t_s, 3.0, 1e-9);
  EXPECT_NEAR(h.views().back().t_s, 5.0, 1e-9);
  h.record(1.0, core::Pose::Identity());  // time went back (a new flight): starts over
  EXPECT_EQ(h.views().size(), 1u);
  h.clear();
  EXPECT_TRUE(h.views().empty());
}

TEST(FailureAnalysis, NamesAndOptions) {
  EXPECT_STREQ(failure_name(FailureKind::kLargeTree), "large_tree");
  EXPECT_STREQ(failure_name(FailureKind::kThinTree), "thin_tree");
  EXPECT_STREQ(failure_name(FailureKind::kFoliage), "foliage");
  EXPECT_STREQ(failure_name(FailureKind::kNarrowFov), "narrow_fov");
  EXPECT_STREQ(failure_name(FailureKind::kLost), "lost");

  FailureOptions o;
  core::ConfigSchema s;
  describe(s, "sim.failures", o);
  EXPECT_EQ(s.entries().size(), 3u);
  EXPECT_NO_THROW(s.validate());
  s.set("sim.failures.view_window_s=3");
  EXPECT_EQ(o.view_window_s, 3.0);
  o.view_window_s = 0;
  EXPECT_THROW(s.validate(), core::ConfigError);
}

}  // namespace
}  // namespace thicket::sim
