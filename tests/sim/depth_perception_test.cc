#include "thicket/sim/depth_perception.h"

#include <gtest/gtest.h>

#include "thicket/world/world_file.h"
#include "vehicle_setup.h"

namespace thicket::sim {
namespace {

using test::down_camera;
using test::front_camera;
using test::library;

TEST(DepthPerception, GroundTruthPointsLieOnTheTreeAhead) {
  world::WorldSpec spec;
  spec.seed = 4;
  spec.extent = {0, -10, 20, 10};
  spec.tree_shape.lean_max_deg = 0;
  spec.stems = {{1, {6.0, 0.0}, 0.5, 14.0}};
  const world::Forest forest = world::build_forest(spec);
  RenderedDepth eyes(DepthSource::kGroundTruth, {}, front_camera(), {});
  VehicleState s;
  s.T_world_body = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0);
  stack::FlightStack stack(test::stack_on_given_pose(stack::PerceptionMode::kDepthImage), library(),
                           down_camera());
  InProcessStack link(stack);
  link.reset(s.T_world_body, 0.0);
  eyes.capture(forest, s, 0.0, link);
  link.step(0.0);  // the inbox hands the frame over
  ASSERT_EQ(stack.memories().size(), 1u);
  std::vector<core::Vec3> points;
  for (const auto& m : stack.memories()[0].points()) points.push_back(m.p_local);
  ASSERT_FALSE(points.empty());
  int on_trunk = 0;
  for (const auto& p : points) {
    // Every point is on the ground or on the trunk (radius 0.25 m). A patch's depth is that
    // of its nearer part, so a ground point sits a little above z = 0, more with range (its
    // patch spans more ground); a trunk point lies off the axis by the radius and less than
    // half a patch. Depths 10 % too far or too near would put the points below the ground or
    // off the trunk.
    const double to_axis = (p.head<2>() - core::Vec2(6.0, 0.0)).norm();
    const bool ground = p.z() >= 0.0 && p.z() < 0.03 * p.x();
    const bool trunk = to_axis > 0.25 && to_axis < 0.4 && p.z() > 0.0 && p.z() < 14.0;
    EXPECT_TRUE(ground || trunk) << p.transpose() << " (" << to_axis << " m from the axis)";
    if (trunk && p.z() > 0.3) ++on_trunk;
    EXPECT_LT(p.x(), 20.0);  // nothing beyond the projection range
  }
  EXPECT_GE(on_trunk, 6);  // the trunk covers several patches of the central columns
  // The patch map has sky patches with no point: fewer points than patches.
  EXPECT_LT(points.size(), 300u);
}

TEST(DepthPerception, PoseBeforeUndoesTheMotion) {
  VehicleState s;
  s.T_world_body = core::pose_from_xyz_ypr({3, 1, 1.5}, 0.3, 0, 0);
  s.v_world_m_s = {2.0, 0.0, 0.0};
  s.omega_body_rad_s = {0, 0, 0.6};
  const core::Pose before = pose_before(s, 0.1);
  EXPECT_NEAR(before.translation().x(), 2.8, 1e-12);
  const core::Vec3 x = before.linear().col(0);
  EXPECT_NEAR(std::atan2(x.y(), x.x()), 0.3 - 0.06, 1e-9);
}

TEST(DepthPerception, CameraImagesPassThroughTheProfileSeededByTime) {
  world::WorldSpec spec;
  spec.seed = 4;
  spec.extent = {0, -10, 20, 10};
  spec.stems = {{1, {6.0, 0.0}, 0.5, 14.0}};
  const world::Forest forest = world::build_forest(spec);
  const render::Renderer renderer{render::RenderOptions{}};
  VehicleState s;
  s.T_world_body = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0);
  s.v_world_m_s = {2, 0, 0};
  const render::Frame ideal =
      renderer.render(forest, front_camera(), s.T_world_body * front_camera().T_body_camera());
  const render::CameraProfile clean{render::CameraProfileOptions{}};
  EXPECT_EQ(camera_image(clean, ideal, front_camera(), s, 0.2, 1).data, ideal.bgr.data);
  render::CameraProfileOptions o;
  o.profile = "realistic";
  const render::CameraProfile real(o);
  const cv::Mat a = camera_image(real, ideal, front_camera(), s, 0.2, 1);
  EXPECT_GT(cv::norm(a, ideal.bgr, cv::NORM_L1), 0.0);
  EXPECT_EQ(cv::norm(a, camera_image(real, ideal, front_camera(), s, 0.2, 1), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, camera_image(real, ideal, front_camera(), s, 0.4, 1), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, camera_image(real, ideal, front_camera(), s, 0.2, 2), cv::NORM_INF), 0.0);
}

TEST(DepthPerception, GroundTruthDepthFliesThroughADensePlot) {
  world::WorldSpec spec;
  spec.seed = 8;
  spec.extent = {0, -20, 60, 20};
  spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, 8).stems_in(spec.extent);
  FixedForestSource forest(world::build_forest(spec), spec.extent);
  RenderedDepth eyes(DepthSource::kGroundTruth, {}, front_camera(), {});
  FlightOptions o;
  o.distance_m = 80;
  stack::FlightStack stack(test::stack_on_given_pose(stack::PerceptionMode::kDepthImage), library(),
                           down_camera());
  SensorRig rig({}, {}, down_camera(), {}, {}, false, 9);
  const auto r = fly(forest, eyes, rig, stack, o, {}, {}, 2);
  EXPECT_GE(r.progress_m, 80.0);
  EXPECT_GT(r.encounters.encountered, 5);
  EXPECT_GE(r.encounters.avoided_pct(), 85.0);
}

}  // namespace
}  // namespace thicket::sim
