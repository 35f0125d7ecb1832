// A vehicle's flight stack from one configuration file: the keys it reads, the keys it
// refuses, and the stacks it builds.
#include "thicket/stack/vehicle_config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"
#include "thicket/perception/feature_set.h"

namespace thicket::stack {
namespace {

// A model of random features fitted to a law of the first, saved at `path`.
void save_model(const perception::FeatureLayout& layout, const std::string& path) {
  const int dims = layout.dims();
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0.0f, 1.0f);
  perception::RowMatrixXf x(400, dims);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  const Eigen::VectorXf y = (0.3f * x.col(0).array() + 2.0f).exp().matrix();
  perception::DepthModel::train(layout, x.topRows(300), y.head(300), x.bottomRows(100), y.tail(100),
                                {}, nullptr)
      .save(path);
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = (thicket::test::scratch_dir() / name).string();
  std::ofstream(path) << text;
  return path;
}

// The message of what `f` throws as E ("" when it throws nothing).
template <class E, class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleConfig, NoFileGivesTheDefaults) {
  const VehicleConfig c = load_vehicle_config("");
  const FlightStackOptions defaults;
  EXPECT_EQ(c.stack.perception_rate_hz, defaults.perception_rate_hz);
  EXPECT_EQ(c.down_camera.width_px, core::default_down_camera().width_px);
  EXPECT_EQ(c.library.select, planning::TrajectoryLibraryOptions{}.select);
}

TEST(VehicleConfig, ReadsTheStacksAndTheCamerasKeys) {
  const std::string path = write("vehicle.yml",
                                 "stack:\n  perception_rate_hz: 10\n"
                                 "planning:\n  library:\n    select: 40\n"
                                 "render:\n  down_camera:\n    width_px: 160\n    height_px: 120\n"
                                 "odometry:\n  flow:\n    grid_cols: 6\n");
  const VehicleConfig c = load_vehicle_config(path);
  EXPECT_EQ(c.stack.perception_rate_hz, 10);
  EXPECT_EQ(c.library.select, 40);
  EXPECT_EQ(c.down_camera.width_px, 160);
  EXPECT_EQ(c.down_camera.height_px, 120);
  EXPECT_EQ(c.stack.odometry.grid_cols, 6);
}

TEST(VehicleConfig, RefusesTheSimulatorsKeysAndBrokenRulesNamingKeyAndFile) {
  const std::string sim = write("sim.yml", "sim:\n  latency:\n    transport_s: 0.1\n");
  const std::string e1 = thrown<core::ConfigError>([&] { load_vehicle_config(sim); });
  EXPECT_NE(e1.find("sim.latency.transport_s"), std::string::npos) << e1;
  EXPECT_NE(e1.find(sim), std::string::npos) << e1;
  const std::string bad = write("bad.yml", "stack:\n  perception_rate_hz: 0\n");
  const std::string e2 = thrown<core::ConfigError>([&] { load_vehicle_config(bad); });
  EXPECT_NE(e2.find("stack.perception_rate_hz"), std::string::npos) << e2;
  const std::string missing = (thicket::test::scratch_dir() / "none.yml").string();
  EXPECT_NE(thrown<core::InputError>([&] { load_vehicle_config(missing); }), "");
}

TEST(VehicleConfig, BuildsAStackWithTheConfiguredLibrary) {
  VehicleConfig c;
  c.library.select = 30;
  c.stack.perception = PerceptionMode::kPoints;
  c.stack.pose = PoseSource::kExternal;
  const auto stack = make_flight_stack(c);
  ASSERT_NE(stack, nullptr);
  EXPECT_EQ(stack->library().size(), 30u);
  // It flies: a pose and an empty point set, then a command at the next step.
  stack->set_goal({core::Vec3::Zero(), core::Vec3::UnitX()});
  stack->add_pose({0.0, core::Pose::Identity()});
  stack->add_points({0.0, {}});
  const StackOutput out = stack->step(0.0);
  EXPECT_TRUE(out.status.replanned);
}

TEST(VehicleConfig, MonocularNeedsAModelThatFitsTheFeatures) {
  VehicleConfig c;
  c.stack.perception = PerceptionMode::kMonocular;
  const std::string e1 = thrown<core::InputError>([&] { make_flight_stack(c); });
  EXPECT_NE(e1.find("depth model"), std::string::npos) << e1;
  const std::string missing = (thicket::test::scratch_dir() / "none.yml").string();
  const std::string e2 = thrown<core::InputError>([&] { make_flight_stack(c, missing); });
  EXPECT_NE(e2.find(missing), std::string::npos) << e2;

  // A model of 7 features on 16 px patches: no group of the features has that size.
  const std::string model = (thicket::test::scratch_dir() / "model.yml").string();
  save_model({320, 240, 16, {{"hog", 0, 7}}}, model);
  const std::string e3 = thrown<core::InputError>([&] { make_flight_stack(c, model); });
  EXPECT_NE(e3.find("hog"), std::string::npos) << e3;
}

TEST(VehicleConfig, MonocularStackPerceivesAFrontFrameWithItsModel) {
  VehicleConfig c;
  c.stack.perception = PerceptionMode::kMonocular;
  c.stack.pose = PoseSource::kExternal;
  const core::CameraOptions& cam = c.front_camera;
  const perception::FeatureExtractor features({"hog", "laws"}, c.features);
  const std::string model = (thicket::test::scratch_dir() / "model.yml").string();
  save_model({cam.width_px, cam.height_px, 16, features.layout()}, model);
  const auto stack = make_flight_stack(c, model);
  stack->set_goal({core::Vec3::Zero(), core::Vec3::UnitX()});
  stack->add_pose({0.0, core::Pose::Identity()});
  cv::Mat image(cam.height_px, cam.width_px, CV_8UC3);
  cv::randu(image, 0, 255);
  const core::PinholeCamera front(cam);
  stack->add_front_frame(core::camera_frame(front, 0.0, image));
  const StackOutput out = stack->step(0.0);
  EXPECT_TRUE(out.status.perceived);
  const cv::Mat& depth = stack->last_depth().nominal;
  EXPECT_EQ(depth.cols, cam.width_px / 16);
  EXPECT_EQ(depth.rows, cam.height_px / 16);
}

}  // namespace
}  // namespace thicket::stack
