#include "thicket/experiment/episode.h"

#include <algorithm>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/core/statistics.h"
#include "thicket/experiment/episode_forest.h"
#include "thicket/experiment/episode_writers.h"
#include "thicket/experiment/selection_folder.h"
#include "thicket/render/illumination.h"
#include "thicket/sim/depth_perception.h"
#include "thicket/stack/flight_stack.h"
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
  std::unique_ptr<sim::FrontSensor> eyes;
  std::shared_ptr<const perception::DepthPredictor> predictor;
  std::unique_ptr<sim::SensorRig> rig;
  planning::TrajectoryLibrary library;
  stack::FlightStackOptions stack_options;  // the configuration's, with the spec's modes
  std::unique_ptr<stack::FlightStack> stack;
  sim::VehicleOptions vehicle;
};

void EpisodeSetupDeleter::operator()(EpisodeSetup* setup) const { delete setup; }

namespace {

std::shared_ptr<const perception::DepthPredictor> load_predictor(const Settings& s,
                                                                 const EpisodeSpec& e) {
  const std::string model = e.model_path.empty() ? kDefaultModelPath : e.model_path;
  if (!fs::exists(model)) {
    throw core::InputError(
        "--model " + model +
        ": no such file (train one: thicket depth train; make model trains "
        "out/model/depth.yml, make model PROFILE=clean out/model/depth_clean.yml)");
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

}  // namespace

EpisodeSetupPtr build_episode(const Settings& s, const EpisodeSpec& e) {
  EpisodeSetupPtr setup(new EpisodeSetup(s, e));
  EpisodeSetup& b = *setup;
  b.flight = s.flight;
  b.render = s.render;
  b.forest = make_forest(s, e);
  const bool rover = e.vehicle == Vehicle::kRover;
  // The flight stack: every option from the configuration, the modes from the spec.
  stack::FlightStackOptions& so = b.stack_options;
  so = s.stack;
  so.latency = s.latency;
  if (rover) {
    so.pursuit.max_speed_m_s = std::min(so.pursuit.max_speed_m_s, s.rover.max_speed_m_s);
    so.altitude.enabled = false;  // it drives on the ground
    // What is less than 0.1 m above the ground is not an obstacle.
    so.projection.min_height_m = std::max(so.projection.min_height_m, 0.1 - s.rover.body_height_m);
  }
  so.pose =
      e.pose == PoseSource::kFlow ? stack::PoseSource::kFlowOdometry : stack::PoseSource::kExternal;
  so.multiple_predictions = e.predictions == Predictions::kMultiple;
  if (e.perception == PerceptionMode::kBlind) {
    so.perception = stack::PerceptionMode::kPoints;
    b.eyes = std::make_unique<sim::NoPerception>();
  } else if (e.perception == PerceptionMode::kKnownObstacles) {
    so.perception = stack::PerceptionMode::kPoints;
    b.eyes = std::make_unique<sim::KnownObstacles>(b.camera, s.known_obstacles);
  } else if (e.perception == PerceptionMode::kMonocular) {
    so.perception = stack::PerceptionMode::kMonocular;
    b.predictor = load_predictor(s, e);
    b.eyes = std::make_unique<sim::FrontCamera>(b.render, b.camera,
                                                1.0 / s.training_flight.camera_rate_hz,
                                                b.predictor->needs_frame_pairs(), e.seed ^ 0xf407);
  } else {
    so.perception = stack::PerceptionMode::kDepthImage;
    b.eyes = std::make_unique<sim::RenderedDepth>(e.perception == PerceptionMode::kStereoDepth
                                                      ? sim::DepthSource::kStereo
                                                      : sim::DepthSource::kGroundTruth,
                                                  b.render, b.camera, s.stereo, e.seed ^ 0xf407);
  }
  const core::PinholeCamera down_camera(s.down_camera);
  // IMU and sonar always (the altitude is held on the sonar); the downward camera for flow.
  b.rig =
      std::make_unique<sim::SensorRig>(s.sensor_rig, b.render, down_camera, s.imu, s.sonar,
                                       e.pose == PoseSource::kFlow, e.seed ^ 0x9e3779b97f4a7c15ULL);
  b.library = planning::TrajectoryLibrary::build(s.library);
  b.stack = std::make_unique<stack::FlightStack>(so, b.library, down_camera, b.predictor);
  b.vehicle.kind = rover ? sim::VehicleKind::kRover : sim::VehicleKind::kQuadrotor;
  b.vehicle.rover = s.rover;
  b.vehicle.quadrotor = s.quadrotor;
  return setup;
}

EpisodeFlight fly_episode(EpisodeSetup& b, const EpisodeProgress& progress, const EpisodeIo& io) {
  const Settings& s = b.s;
  const auto& camera = b.camera;
  const sim::FlightOptions& flight = b.flight;
  EpisodeFlight out;
  // Depth examples: a few frames spread along the flight, with the truth rendered beside.
  auto& examples = out.examples;
  const int n_examples = depth_mode(b.spec.perception) && b.spec.depth_examples ? 4 : 0;
  const perception::PatchGrid grid(camera.width(), camera.height(), s.stack.depth_grid);
  std::unique_ptr<render::Renderer> truth_renderer;
  if (n_examples > 0) truth_renderer = std::make_unique<render::Renderer>(b.render);
  double next_example_m = std::min(20.0, 0.1 * flight.distance_m);

  Snapshot& snap = out.snapshot;
  double next_progress_m = 0;
  sim::FlightHooks hooks;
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
    if (!snap.taken && v.stack && v.progress_m >= std::min(50.0, 0.25 * flight.distance_m) &&
        v.plan->best >= 0 && !v.stack->memories()[0].empty()) {
      snap.taken = true;
      snap.T_world_body = v.T_world_body;
      snap.best = v.plan->best;
      for (std::size_t i = 0; i < b.library.size(); ++i) {
        std::vector<core::Vec3> w;
        for (const auto& q : b.library[i].resample(0.25)) w.push_back(v.plan->T_local_start * q);
        snap.fan.push_back(w);
        snap.in_collision.push_back(v.plan->scores[i].in_collision);
      }
      for (const auto& m : v.stack->memories()[0].points()) snap.points.push_back(m.p_local);
    }
    if (v.stack && v.perceived && static_cast<int>(examples.size()) < n_examples &&
        v.progress_m >= next_example_m) {
      next_example_m += flight.distance_m / n_examples;
      DepthExample ex;
      ex.distance_m = v.progress_m;
      const core::Pose T_world_camera = last_truth.T_world_body * camera.T_body_camera();
      const world::Forest& f =
          b.forest.source->around(last_truth.T_world_body.translation().head<2>());
      const auto frame = truth_renderer->render(f, camera, T_world_camera);
      const auto labels = perception::patch_depth_labels(frame.depth_m, grid, s.stack.depth_labels);
      ex.truth_m = cv::Mat(grid.rows(), grid.cols(), CV_32F);
      std::copy(labels.begin(), labels.end(), ex.truth_m.ptr<float>());
      ex.image_bgr = frame.bgr;
      const perception::DepthMaps& maps = v.stack->last_depth();
      ex.nominal_m = maps.nominal.clone();
      if (b.spec.perception == PerceptionMode::kMonocular) {
        ex.near_m = maps.near.clone();
        ex.far_m = maps.far.clone();
      }
      examples.push_back(std::move(ex));
    }
    if (progress && v.progress_m >= next_progress_m) {
      progress(v.progress_m, flight.distance_m);
      next_progress_m = v.progress_m + 10.0;
    }
  };

  hooks.recorder = io.recorder;
  sim::InProcessStack in_process(*b.stack);
  std::unique_ptr<sim::StackLink> remote;
  if (io.remote_stack) remote = io.remote_stack(b.stack_options);
  out.result = sim::fly(*b.forest.source, *b.eyes, *b.rig, remote ? *remote : in_process, flight,
                        b.vehicle, s.encounters, b.spec.seed, hooks);
  if (progress) progress(out.result.progress_m, flight.distance_m);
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
  m.speed_m_s = b.stack_options.pursuit.max_speed_m_s;
  m.seed = e.seed;
  m.progress_m = result.progress_m;
  m.path_m = result.path_m;
  m.heading_away_s = result.heading_away_s;
  m.longest_heading_away_s = result.longest_heading_away_s;
  m.interventions_per_km = result.interventions_per_km();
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
  m.perception_rate_hz = b.stack_options.perception_rate_hz;
  m.perception_latency_s_p50 = core::quantile(result.perception_latency_s, 0.5);
  m.frames_dropped = result.frames_dropped;
  for (int k = 0; k < sim::kFaultKinds; ++k) {
    if (result.fault_bursts[k] > 0) {
      m.fault_bursts[sim::fault_name(static_cast<sim::FaultKind>(k))] = result.fault_bursts[k];
    }
  }
  m.front_blank_frames = result.front_blank_frames;
  m.sonar_spikes = result.sonar_spikes;
  m.nonfinite_commands = result.nonfinite_commands;
  m.gyro_disagrees_s = result.gyro_disagrees_s;
  m.replan_rate_hz = 1.0 / b.stack_options.planner.replan_period_s;
  m.realtime_factor = result.wall_s > 0 ? result.time_s / result.wall_s : 0.0;
  if (e.pose == PoseSource::kFlow) {
    FlowPoseSummary f;
    f.frames = b.rig->frames();
    f.ok_share = result.odometry_ok_share;  // the stack's, wherever it ran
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
                           const EpisodeProgress& progress, const EpisodeIo& io) {
  const EpisodeSpec e = resolve_spec(spec);
  // Refuses a non-empty folder that is not an earlier flight before anything is flown.
  core::StagedFolder out(out_dir, "summary.json");
  EpisodeSetupPtr setup = build_episode(s, e);
  const EpisodeFlight flight = fly_episode(*setup, progress, io);
  EpisodeOutcome outcome;
  outcome.summary = summarize_episode(*setup, flight);
  outcome.files = write_episode(out.path(), s, e, setup->forest, flight, outcome.summary);
  out.commit();
  return outcome;
}

}  // namespace thicket::experiment
