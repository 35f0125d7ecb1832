#include "thicket/experiment/episode.h"

#include <algorithm>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/experiment/episode_forest.h"
#include "thicket/experiment/episode_writers.h"
#include "thicket/experiment/selection_folder.h"
#include "thicket/render/illumination.h"
#include "thicket/sim/depth_perception.h"
#include "thicket/world/point_cloud.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

// Everything a flight is flown with; built once per episode.
struct EpisodeSetup {
  EpisodeSetup(const Settings& settings, const EpisodeSpec& resolved)
      : s(settings), spec(resolved), camera(settings.front_camera) {}

  const Settings& s;
  EpisodeSpec spec;
  sim::FlightOptions flight;
  render::RenderOptions render;
  core::PinholeCamera camera;
  EpisodeForest forest;
  std::unique_ptr<sim::Perception> eyes;
  std::shared_ptr<const perception::DepthPredictor> predictor;
  std::unique_ptr<sim::PoseEstimator> pose;           // --pose flow
  const sim::FlowPoseEstimator* flow_pose = nullptr;  // the estimator inside `pose`
  planning::TrajectoryLibrary library;
  sim::FlightStackOptions stack;
};

void EpisodeSetupDeleter::operator()(EpisodeSetup* setup) const { delete setup; }

namespace {

std::shared_ptr<const perception::DepthPredictor> load_predictor(const Settings& s,
                                                                 const EpisodeSpec& e) {
  const std::string model = e.model_path.empty() ? kDefaultModelPath : e.model_path;
  if (!fs::exists(model)) {
    throw core::InputError("--model " + model + ": no such file (train one: thicket depth train," +
                           " or run make run once)");
  }
  std::string path = model;
  if (fs::is_directory(model)) {
    path = choose_prefix(model, s.depth.budget_ms).model_path;
  } else if (s.depth.budget_ms > 0) {
    throw core::InputError(
        "--budget-ms (perception.depth.budget_ms) needs --model to be a selection folder "
        "(thicket features select), not the model file " +
        model);
  }
  return std::make_shared<const perception::DepthPredictor>(perception::DepthModel::load(path),
                                                            s.features);
}

// The downward-camera odometry as the loop's pose.
class FlowPose : public sim::PoseEstimator {
 public:
  explicit FlowPose(std::unique_ptr<sim::FlowPoseEstimator> estimator)
      : estimator_(std::move(estimator)) {}
  std::string name() const override { return "flow"; }
  void step(const world::Forest& forest, const sim::VehicleState& truth, double t_s) override {
    estimator_->step(forest, truth, t_s);
  }
  core::Pose T_world_body() const override { return estimator_->T_world_body(); }
  void reset(const core::Pose& T_world_body) override { estimator_->reset(T_world_body); }
  const sim::FlowPoseEstimator& estimator() const { return *estimator_; }

 private:
  std::unique_ptr<sim::FlowPoseEstimator> estimator_;
};

}  // namespace

EpisodeSetupPtr build_episode(const Settings& s, const EpisodeSpec& e) {
  EpisodeSetupPtr setup(new EpisodeSetup(s, e));
  EpisodeSetup& b = *setup;
  b.flight = s.flight;
  // The cruise speed is the pursuit's bound (the loop sets one from the other).
  b.flight.speed_m_s = s.pursuit.max_speed_m_s;
  b.render = s.render;
  b.forest = make_forest(s, e);
  auto projection = s.projection;
  // The rover drives on the ground: what is less than 0.1 m above it is not an obstacle.
  if (e.vehicle == Vehicle::kRover) {
    projection.min_height_m = std::max(projection.min_height_m, 0.1 - s.rover.body_height_m);
  }
  if (e.perception == PerceptionMode::kKnownObstacles) {
    b.eyes = std::make_unique<sim::KnownObstacles>(b.camera, s.known_obstacles);
  } else if (e.perception == PerceptionMode::kMonocular) {
    b.predictor = load_predictor(s, e);
    b.eyes = std::make_unique<sim::MonocularDepth>(
        b.predictor, e.predictions == Predictions::kMultiple, b.render, b.camera, projection,
        1.0 / s.training_flight.camera_rate_hz);
  } else {
    b.eyes = std::make_unique<sim::RenderedDepth>(
        e.perception == PerceptionMode::kStereoDepth ? "stereo" : "groundtruth", b.render, b.camera,
        s.patch_grid, s.labels, s.stereo, projection);
  }
  if (e.pose == PoseSource::kFlow) {
    // Anchored where the flight starts; the loop resets it at every (re)start anyway.
    auto flow = std::make_unique<FlowPose>(std::make_unique<sim::FlowPoseEstimator>(
        s.flow_pose, b.render, core::PinholeCamera(s.down_camera), s.imu, s.sonar, s.odometry_flow,
        core::Pose::Identity(), e.seed ^ 0x9e3779b97f4a7c15ULL));
    b.flow_pose = &flow->estimator();
    b.pose = std::move(flow);
  }
  b.library = planning::TrajectoryLibrary::build(s.library);
  b.stack.vehicle =
      e.vehicle == Vehicle::kRover ? sim::VehicleKind::kRover : sim::VehicleKind::kQuadrotor;
  b.stack.rover = s.rover;
  b.stack.planner = s.planner;
  b.stack.memory = s.memory;
  b.stack.pursuit = s.pursuit;
  b.stack.quadrotor = s.quadrotor;
  b.stack.encounters = s.encounters;
  return setup;
}

EpisodeFlight fly_episode(EpisodeSetup& b, const EpisodeProgress& progress) {
  const Settings& s = b.s;
  const auto& camera = b.camera;
  const sim::FlightOptions& flight = b.flight;
  EpisodeFlight out;
  // Depth examples: a few frames spread along the flight, with the truth rendered beside.
  auto& examples = out.examples;
  const int n_examples = depth_mode(b.spec.perception) && b.spec.depth_examples ? 4 : 0;
  const perception::PatchGrid grid(camera.width(), camera.height(), s.patch_grid);
  std::unique_ptr<render::Renderer> truth_renderer;
  if (n_examples > 0) truth_renderer = std::make_unique<render::Renderer>(b.render);
  double next_example_m = std::min(20.0, 0.1 * flight.distance_m);

  Snapshot& snap = out.snapshot;
  double next_progress_m = 0;
  sim::FlightHooks hooks;
  if (b.pose) hooks.pose = b.pose.get();
  sim::VehicleState last_truth;  // at the last perception frame (on_replan follows it)
  sim::ViewHistory views(s.failures.view_window_s);
  world::RayFilter occluders;
  occluders.skip_crowns = render::illumination_preset(b.render.illumination).bare_trees;
  hooks.on_perceive = [&](const sim::VehicleState& truth, double t_s) {
    last_truth = truth;
    views.record(t_s, truth.T_world_body * camera.T_body_camera());
  };
  hooks.on_intervention = [&](const world::Forest& f, const world::Contact& contact,
                              const core::Vec3& p_world, double t_s) {
    const auto kind =
        sim::classify_failure(f, camera, views, contact, p_world, t_s, s.failures, occluders);
    views.clear();  // the vehicle is put back: what it saw before is no longer in view
    return std::string(sim::failure_name(kind));
  };
  hooks.on_replan = [&](const sim::ReplanView& v) {
    if (!snap.taken && v.distance_m >= std::min(50.0, 0.25 * flight.distance_m) &&
        v.plan.best >= 0 && !v.memories[0].empty()) {
      snap.taken = true;
      snap.T_world_body = v.T_world_body;
      snap.best = v.plan.best;
      for (std::size_t i = 0; i < b.library.size(); ++i) {
        std::vector<core::Vec3> w;
        for (const auto& q : b.library[i].resample(0.25)) w.push_back(v.plan.T_local_start * q);
        snap.fan.push_back(w);
        snap.in_collision.push_back(v.plan.scores[i].in_collision);
      }
      for (const auto& m : v.memories[0].points()) snap.points.push_back(m.p_local);
    }
    if (v.perceived && static_cast<int>(examples.size()) < n_examples &&
        v.distance_m >= next_example_m) {
      next_example_m += flight.distance_m / n_examples;
      DepthExample ex;
      ex.distance_m = v.distance_m;
      const core::Pose T_world_camera = last_truth.T_world_body * camera.T_body_camera();
      const world::Forest& f =
          b.forest.source->around(last_truth.T_world_body.translation().head<2>());
      const auto frame = truth_renderer->render(f, camera, T_world_camera);
      const auto labels = perception::patch_depth_labels(frame.depth_m, grid, s.labels);
      ex.truth_m = cv::Mat(grid.rows(), grid.cols(), CV_32F);
      std::copy(labels.begin(), labels.end(), ex.truth_m.ptr<float>());
      ex.image_bgr = frame.bgr;
      if (auto* mono = dynamic_cast<sim::MonocularDepth*>(b.eyes.get())) {
        ex.nominal_m = mono->last_maps().nominal.clone();
        ex.near_m = mono->last_maps().near.clone();
        ex.far_m = mono->last_maps().far.clone();
      } else if (auto* rendered = dynamic_cast<sim::RenderedDepth*>(b.eyes.get())) {
        ex.nominal_m = rendered->last_depth().clone();
      }
      examples.push_back(std::move(ex));
    }
    if (progress && v.distance_m >= next_progress_m) {
      progress(v.distance_m, flight.distance_m);
      next_progress_m = v.distance_m + 10.0;
    }
  };

  out.result = sim::fly(*b.forest.source, *b.eyes, b.library, flight, b.stack, b.spec.seed, hooks);
  if (progress) progress(out.result.distance_m, flight.distance_m);
  return out;
}

EpisodeSummary summarize_episode(const EpisodeSetup& b, const EpisodeFlight& flight) {
  const EpisodeSpec& e = b.spec;
  const sim::FlightResult& result = flight.result;
  const auto& n = result.encounters;
  EpisodeSummary m;
  m.scenario = mode_name(e.scenario);
  m.perception = mode_name(e.perception);
  m.predictions = mode_name(e.predictions);
  m.pose = mode_name(e.pose);
  m.vehicle = mode_name(e.vehicle);
  m.forest = b.forest.description;
  m.illumination = b.render.illumination;
  m.speed_m_s = e.vehicle == Vehicle::kRover ? std::min(b.flight.speed_m_s, b.s.rover.max_speed_m_s)
                                             : b.flight.speed_m_s;
  m.seed = e.seed;
  m.distance_m = result.distance_m;
  m.time_s = result.time_s;
  m.timed_out = result.timed_out;
  m.crossings = result.crossings;
  m.interventions = static_cast<long>(result.interventions.size());
  m.mean_distance_between_interventions_m = result.mean_distance_between_interventions_m();
  m.trees_encountered = n.encountered;
  m.trees_avoided = n.avoided;
  m.trees_avoided_pct = n.avoided_pct();
  m.large_trees_avoided_pct = n.large_avoided_pct();
  m.small_trees_avoided_pct = n.small_avoided_pct();
  m.large_trees_encountered = n.large_encountered;
  m.large_trees_avoided = n.large_avoided;
  m.small_trees_encountered = n.small_encountered;
  m.small_trees_avoided = n.small_avoided;
  for (const auto& iv : result.interventions) m.failures.add(iv.failure);
  m.replan_ms_p50 = result.replan_ms_quantile(0.5);
  m.replan_ms_p99 = result.replan_ms_quantile(0.99);
  m.perception_ms_p50 = result.perception_ms_quantile(0.5);
  m.perception_ms_p99 = result.perception_ms_quantile(0.99);
  m.perception_rate_hz = b.flight.perception_rate_hz;
  m.replan_rate_hz = 1.0 / b.s.planner.replan_period_s;
  m.realtime_factor = result.wall_s > 0 ? result.time_s / result.wall_s : 0.0;
  if (b.flow_pose) {
    FlowPoseSummary f;
    f.frames = b.flow_pose->frames();
    f.ok_share = b.flow_pose->ok_share();
    // Drift: mean over the trajectory of the horizontal error of the estimate.
    double err = 0;
    for (const auto& p : result.trajectory) {
      err +=
          (p.T_world_body_estimate.translation() - p.T_world_body.translation()).head<2>().norm();
    }
    f.error_mean_m = result.trajectory.empty() ? 0.0 : err / result.trajectory.size();
    m.flow_pose = f;
  }
  if (b.predictor) m.depth_groups = static_cast<long>(b.predictor->model().layout().groups.size());
  return m;
}

EpisodeOutcome run_episode(const Settings& s, const EpisodeSpec& spec, const fs::path& out_dir,
                           const EpisodeProgress& progress) {
  const EpisodeSpec e = resolve_spec(spec);
  // Refuses a non-empty folder that is not an earlier flight before anything is flown.
  core::StagedFolder out(out_dir, "summary.json");
  EpisodeSetupPtr setup = build_episode(s, e);
  const EpisodeFlight flight = fly_episode(*setup, progress);
  EpisodeOutcome outcome;
  outcome.summary = summarize_episode(*setup, flight);
  outcome.files = write_episode(out.path(), s, e, setup->forest, flight, outcome.summary);
  out.commit();
  return outcome;
}

}  // namespace thicket::experiment
