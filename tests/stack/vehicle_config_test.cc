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

TEST(VehicleConfig, NoFileGivesTheDefaultsAndAnEmptyFileToo) {
  const std::string empty = write("empty.yml", "# nothing\n");
  for (const std::string& path : {std::string(), empty}) {
    const VehicleConfig c = load_vehicle_config(path);
    EXPECT_EQ(c.stack.perception_rate_hz, 5.0) << path;
    EXPECT_EQ(c.library.select, 78) << path;
    EXPECT_EQ(c.down_camera.width_px, core::default_down_camera().width_px) << path;
  }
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
  for (const std::string key :
       {"sim.latency.transport_s", "world.generator.density_per_m2", "render.max_range_m"}) {
    std::string yaml, indent;
    std::size_t from = 0;
    for (std::size_t dot; (dot = key.find('.', from)) != std::string::npos; from = dot + 1) {
      yaml += indent + key.substr(from, dot - from) + ":\n";
      indent += "  ";
    }
    yaml += indent + key.substr(from) + ": 1\n";
    const std::string path = write("sim.yml", yaml);
    const std::string e = thrown<core::ConfigError>([&] { load_vehicle_config(path); });
    EXPECT_NE(e.find(key), std::string::npos) << e;
    EXPECT_NE(e.find(path), std::string::npos) << e;
  }
  const std::string bad = write("bad.yml", "stack:\n  perception_rate_hz: 0\n");
  const std::string e2 = thrown<core::ConfigError>([&] { load_vehicle_config(bad); });
  EXPECT_NE(e2.find("stack.perception_rate_hz"), std::string::npos) << e2;
  EXPECT_NE(e2.find(bad), std::string::npos) << e2;
  const std::string missing = (thicket::test::scratch_dir() / "none.yml").string();
  const std::string e3 = thrown<core::InputError>([&] { load_vehicle_config(missing); });
  EXPECT_NE(e3.find(missing), std::string::npos) << e3;
}

TEST(VehicleConfig, BuildsAStackWithTheConfiguredLibraryAndDownwardCamera) {
  VehicleConfig c;
  c.library.select = 30;
  c.down_camera.width_px = 160;
  c.down_camera.height_px = 120;
  c.stack.odometry.grid_spacing_px = 11;  // the grid fits the smaller frames
  c.stack.odometry.window_px = 9;
  c.stack.odometry.search_margin_px = 12;
  const auto stack = make_flight_stack(c, PerceptionMode::kPoints, PoseSource::kFlowOdometry);
  ASSERT_NE(stack, nullptr);
  EXPECT_EQ(stack->library().size(), 30u);
  EXPECT_EQ(stack->options().perception, PerceptionMode::kPoints);
  EXPECT_EQ(stack->options().pose, PoseSource::kFlowOdometry);
  // Downward frames are of the configured camera's size: the default one's is refused.
  const core::PinholeCamera down(c.down_camera);
  stack->add_down_frame(core::camera_frame(down, 0.0, cv::Mat(120, 160, CV_8UC1, cv::Scalar(90))));
  const core::PinholeCamera other(core::default_down_camera());
  const cv::Mat big(other.intrinsics().height_px, other.intrinsics().width_px, CV_8UC1,
                    cv::Scalar(90));
  EXPECT_NE(thrown<core::InputError>(
                [&] { stack->add_down_frame(core::camera_frame(other, 0.05, big)); }),
            "");
}

TEST(VehicleConfig, AStackOfPointsAndAnOutsidePoseFliesTowardTheGoal) {
  const auto stack = make_flight_stack({}, PerceptionMode::kPoints, PoseSource::kExternal);
  stack->set_goal({core::Vec3::Zero(), core::Vec3::UnitX()});
  StackOutput out;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.02 * k;
    stack->add_pose({t, core::Pose::Identity()});
    if (k % 10 == 0) stack->add_points({t, {}});
    out = stack->step(t);
  }
  EXPECT_EQ(out.status.plan, planning::PlanStatus::kNoPoints);
  EXPECT_EQ(out.status.action, SafeAction::kNone);
  EXPECT_GT(out.command.setpoint.x(), 0.1);
}

TEST(VehicleConfig, MonocularNeedsAModelThatFitsTheFeaturesAndTheCamera) {
  const VehicleConfig c;
  auto make = [&](const std::string& model) {
    return thrown<core::InputError>(
        [&] { make_flight_stack(c, PerceptionMode::kMonocular, PoseSource::kExternal, model); });
  };
  const std::string e1 = make("");
  EXPECT_NE(e1.find("no depth model given"), std::string::npos) << e1;
  const std::string missing = (thicket::test::scratch_dir() / "none.yml").string();
  const std::string e2 = make(missing);
  EXPECT_NE(e2.find(missing), std::string::npos) << e2;

  // A model of 7 features on 16 px patches: no group of the features has that size.
  const std::string model = (thicket::test::scratch_dir() / "model.yml").string();
  save_model({320, 240, 16, {{"hog", 0, 7}}}, model);
  const std::string e3 = make(model);
  EXPECT_NE(e3.find(model + ": "), std::string::npos) << e3;
  EXPECT_NE(e3.find("hog"), std::string::npos) << e3;

  // A model of the right groups, trained on images of another size than the front camera's.
  const perception::FeatureExtractor features({"hog"}, c.features);
  const std::string other = (thicket::test::scratch_dir() / "other.yml").string();
  save_model({c.front_camera.width_px * 2, c.front_camera.height_px * 2, 16, features.layout()},
             other);
  const std::string e4 = make(other);
  EXPECT_NE(e4.find(other + ": trained on "), std::string::npos) << e4;
  EXPECT_NE(e4.find("render.front_camera"), std::string::npos) << e4;
}

TEST(VehicleConfig, MonocularStackPerceivesAFrontFrameWithItsModel) {
  const VehicleConfig c;
  const core::CameraOptions& cam = c.front_camera;
  const perception::FeatureExtractor features({"hog", "laws"}, c.features);
  const std::string model = (thicket::test::scratch_dir() / "model.yml").string();
  save_model({cam.width_px, cam.height_px, 16, features.layout()}, model);
  const auto stack = make_flight_stack(c, PerceptionMode::kMonocular, PoseSource::kExternal, model);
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
