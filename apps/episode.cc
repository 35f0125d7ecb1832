#include "episode.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.h"
#include "flight_pictures.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/render/illumination.h"
#include "thicket/sim/depth_perception.h"
#include "thicket/sim/flight_loop.h"
#include "thicket/stack/flight_stack.h"
#include "thicket/world/point_cloud.h"
#include "world_loading.h"

namespace thicket::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void check_choice(const std::string& flag, const std::string& value,
                  const std::vector<std::string>& choices) {
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw core::InputError(flag + " " + value + ": expected one of " + list);
}

bool depth_mode(const std::string& perception) {
  return perception == "groundtruth-depth" || perception == "stereo-depth" ||
         perception == "monocular";
}

// The forest the vehicle flies through (and, in the hardware-in-the-loop scenario, the
// virtual one the planner is fed and collisions are counted against).
struct ForestChoice {
  std::unique_ptr<sim::ForestSource> source;
  bool bounded = false;
  std::string description;
};

ForestChoice make_forest(const Settings& s, const EpisodeSpec& e) {
  ForestChoice f;
  const bool hil = e.scenario == "uav-hardware-in-the-loop";
  const std::string world_path = hil ? "" : e.world_path;
  std::string stem_map = hil ? e.virtual_obstacles_path : e.stem_map_path;
  if (hil && stem_map.empty()) {
    throw core::InputError("--scenario uav-hardware-in-the-loop needs --virtual-obstacles FILE");
  }
  if (hil && fs::path(stem_map).extension() == ".ply") {
    // A point cloud: every point a small obstacle (world/point_cloud.h).
    const world::PointCloud cloud = world::read_ply_points(stem_map);
    world::Forest points = world::point_obstacle_forest(cloud.points, s.point_obstacles,
                                                        world::Ground(s.ground, e.seed));
    if (points.trees().empty()) {
      throw core::InputError("--virtual-obstacles " + stem_map +
                             ": no point above the ground (world.point_obstacles.min_z_m)");
    }
    std::ostringstream os;
    os << "virtual obstacles of point cloud " << stem_map << " (" << points.trees().size()
       << " points)";
    f.description = os.str();
    f.source = std::make_unique<sim::FixedForestSource>(std::move(points),
                                                        world::points_extent(cloud.points));
    f.bounded = true;
    return f;
  }
  if (!world_path.empty() || !stem_map.empty()) {
    const world::WorldSpec spec = load_world(world_path, stem_map, s, e.seed);
    f.source = std::make_unique<sim::FixedForestSource>(world::build_forest(spec),
                                                        world::stems_extent(spec.stems));
    f.bounded = true;
    f.description = (hil ? "virtual obstacles of " : "") + spec.source;
  } else {
    auto gen = s.generator;
    if (e.density_per_m2 > 0) gen.density_per_m2 = e.density_per_m2;
    f.source = std::make_unique<sim::StreamingForestSource>(
        world::StreamingForest(s.streaming, gen, s.tree, s.ground, e.seed));
    std::ostringstream os;
    os << "generated, one tree per " << std::setprecision(3) << 1.0 / gen.density_per_m2 << " m^2";
    f.description = os.str();
  }
  return f;
}

std::shared_ptr<const perception::DepthPredictor> load_predictor(const Settings& s,
                                                                 const EpisodeSpec& e) {
  const std::string model = e.model_path.empty() ? kDefaultModelPath : e.model_path;
  if (!fs::exists(model)) {
    throw core::InputError("--model " + model + ": no such file (train one: thicket depth train," +
                           " or run make run once)");
  }
  std::string path = model;
  if (fs::is_directory(model)) {
    path = choose_prefix(model, e.budget_ms > 0 ? e.budget_ms : s.depth.budget_ms).model_path;
  } else if (e.budget_ms > 0) {
    throw core::InputError("--budget-ms needs --model to be a selection folder (thicket features " +
                           std::string("select), not the model file ") + model);
  }
  return std::make_shared<const perception::DepthPredictor>(perception::DepthModel::load(path),
                                                            s.features);
}

std::string csv_pose(const core::Pose& T) {
  const core::Vec3 p = T.translation();
  const core::Vec3 x = T.linear().col(0);
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << p.x() << "," << p.y() << "," << p.z() << ","
     << std::atan2(x.y(), x.x()) * 180.0 / core::kPi;
  return os.str();
}

void write_events(const fs::path& path, const sim::FlightResult& r) {
  std::ofstream csv(path);
  csv << "t_s,event,detail,x_m,y_m,distance_m\n";
  std::size_t i = 0;
  auto intervention = [&](const sim::Intervention& iv) {
    csv << iv.t_s << ",intervention," << world::kind_name(iv.kind) << " of tree " << iv.stem_id
        << (iv.failure.empty() ? "" : " (" + iv.failure + ")") << "," << iv.p_world.x() << ","
        << iv.p_world.y() << "," << iv.distance_m << "\n";
  };
  for (const auto& rp : r.replans) {
    while (i < r.interventions.size() && r.interventions[i].t_s <= rp.t_s) {
      intervention(r.interventions[i++]);
    }
    csv << rp.t_s << ",replan," << planning::to_string(rp.status) << " best " << rp.best << " "
        << rp.points << " points " << std::setprecision(3) << rp.ms << " ms,,,\n";
  }
  for (; i < r.interventions.size(); ++i) intervention(r.interventions[i]);
}

}  // namespace

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names{"rover-stereo", "rover-monocular",
                                              "uav-known-obstacles", "uav-hardware-in-the-loop",
                                              "whole-system"};
  return names;
}

json spec_to_json(const EpisodeSpec& s) {
  return {{"scenario", s.scenario},
          {"perception", s.perception},
          {"predictions", s.predictions},
          {"pose", s.pose},
          {"vehicle", s.vehicle},
          {"world_path", s.world_path},
          {"stem_map_path", s.stem_map_path},
          {"virtual_obstacles_path", s.virtual_obstacles_path},
          {"model_path", s.model_path},
          {"illumination", s.illumination},
          {"density_per_m2", s.density_per_m2},
          {"speed_m_s", s.speed_m_s},
          {"distance_m", s.distance_m},
          {"budget_ms", s.budget_ms},
          {"depth_examples", s.depth_examples}};
}

EpisodeSpec resolve_spec(const EpisodeSpec& spec) {
  EpisodeSpec e = spec;
  if (!e.scenario.empty()) {
    check_choice("--scenario", e.scenario, scenario_names());
    if (e.scenario == "rover-stereo") {
      e.vehicle = "rover";
      e.perception = "stereo-depth";
    } else if (e.scenario == "rover-monocular") {
      e.vehicle = "rover";
      e.perception = "monocular";
    } else if (e.scenario == "uav-known-obstacles" || e.scenario == "uav-hardware-in-the-loop") {
      e.vehicle = "quadrotor";
      e.perception = "known-obstacles";
    } else {  // whole-system
      e.vehicle = "quadrotor";
      e.perception = "monocular";
      e.predictions = "multiple";
      e.pose = "flow";
    }
  }
  check_choice("--perception", e.perception,
               {"known-obstacles", "groundtruth-depth", "stereo-depth", "monocular"});
  if (e.predictions.empty()) e.predictions = e.perception == "monocular" ? "multiple" : "single";
  check_choice("--predictions", e.predictions, {"single", "multiple"});
  if (e.predictions == "multiple" && e.perception != "monocular") {
    throw core::InputError("--predictions multiple needs --perception monocular (the depth " +
                           std::string("model's error table makes the near and far maps); ") +
                           e.perception + " gives one map");
  }
  check_choice("--pose", e.pose, {"groundtruth", "flow"});
  check_choice("--vehicle", e.vehicle, {"quadrotor", "rover"});
  if (!e.illumination.empty())
    check_choice("--illumination", e.illumination, render::illumination_names());
  if (e.speed_m_s != 0 && !(e.speed_m_s > 0 && e.speed_m_s <= 10)) {
    throw core::InputError("--speed " + std::to_string(e.speed_m_s) + ": must be in (0, 10] m/s");
  }
  if (e.distance_m != 0 && !(e.distance_m > 0)) {
    throw core::InputError("--distance " + std::to_string(e.distance_m) + ": must be > 0 m");
  }
  if (e.density_per_m2 != 0 && !(e.density_per_m2 > 0 && e.density_per_m2 <= 0.5)) {
    throw core::InputError("--density " + std::to_string(e.density_per_m2) +
                           ": must be in (0, 0.5] trees per m^2");
  }
  if (e.budget_ms < 0) throw core::InputError("--budget-ms must be >= 0 (0: every group)");
  if (!e.world_path.empty() && !e.stem_map_path.empty()) {
    throw core::InputError("--world and --stem-map: give one of them");
  }
  return e;
}

EpisodeOutcome run_episode(const Settings& s, const EpisodeSpec& spec_in, const fs::path& out_dir,
                           const EpisodeProgress& progress) {
  const EpisodeSpec e = resolve_spec(spec_in);
  // Refuses a non-empty folder that is not an earlier flight before anything is flown.
  core::StagedFolder out(out_dir, "summary.json");
  auto flight = s.flight;
  if (e.distance_m > 0) flight.distance_m = e.distance_m;
  const double speed_m_s = e.speed_m_s > 0 ? e.speed_m_s : s.stack.pursuit.max_speed_m_s;
  auto render_opts = s.render;
  if (!e.illumination.empty()) render_opts.illumination = e.illumination;

  ForestChoice forest = make_forest(s, e);
  const core::PinholeCamera camera(s.front_camera);
  const bool rover = e.vehicle == "rover";
  // The flight stack: every option from the configuration, the modes from the spec.
  stack::FlightStackOptions so = s.stack;
  so.pursuit.max_speed_m_s = rover ? std::min(speed_m_s, s.rover.max_speed_m_s) : speed_m_s;
  so.pose = e.pose == "flow" ? stack::PoseSource::kFlowOdometry : stack::PoseSource::kExternal;
  so.multiple_predictions = e.predictions == "multiple";
  so.perception = e.perception == "known-obstacles" ? stack::PerceptionMode::kPoints
                  : e.perception == "monocular"     ? stack::PerceptionMode::kMonocular
                                                    : stack::PerceptionMode::kDepthImage;
  if (rover) {
    so.altitude.enabled = false;  // it drives on the ground
    // What is less than 0.1 m above the ground is not an obstacle.
    so.projection.min_height_m = std::max(so.projection.min_height_m, 0.1 - s.rover.body_height_m);
  }
  std::unique_ptr<sim::FrontSensor> eyes;
  std::shared_ptr<const perception::DepthPredictor> predictor;
  if (e.perception == "known-obstacles") {
    eyes = std::make_unique<sim::KnownObstacles>(camera, s.known_obstacles);
  } else if (e.perception == "monocular") {
    predictor = load_predictor(s, e);
    eyes = std::make_unique<sim::FrontCamera>(render_opts, camera,
                                              1.0 / s.training_flight.camera_rate_hz);
  } else {
    eyes = std::make_unique<sim::RenderedDepth>(e.perception == "stereo-depth"
                                                    ? sim::DepthSource::kStereo
                                                    : sim::DepthSource::kGroundTruth,
                                                render_opts, camera, s.stereo);
  }
  const core::PinholeCamera down_camera(s.down_camera);
  sim::SensorRig rig(s.sensor_rig, render_opts, down_camera, s.imu, s.sonar, e.pose == "flow",
                     e.seed ^ 0x9e3779b97f4a7c15ULL);
  const auto library = planning::TrajectoryLibrary::build(s.library);
  stack::FlightStack flight_stack(so, library, down_camera, predictor);
  sim::VehicleOptions vehicle;
  vehicle.kind = rover ? sim::VehicleKind::kRover : sim::VehicleKind::kQuadrotor;
  vehicle.rover = s.rover;
  vehicle.quadrotor = s.quadrotor;

  // Depth examples: a few frames spread along the flight, with the truth rendered beside.
  std::vector<DepthExample> examples;
  const int n_examples = depth_mode(e.perception) && e.depth_examples ? 4 : 0;
  const perception::PatchGrid grid(camera.width(), camera.height(), s.stack.depth_grid);
  std::unique_ptr<render::Renderer> truth_renderer;
  if (n_examples > 0) truth_renderer = std::make_unique<render::Renderer>(render_opts);
  double next_example_m = std::min(20.0, 0.1 * flight.distance_m);

  Snapshot snap;
  double next_progress_m = 0;
  sim::FlightHooks hooks;
  sim::VehicleState last_truth;  // at the last perception frame (on_replan follows it)
  sim::ViewHistory views(s.failures.view_window_s);
  world::RayFilter occluders;
  occluders.skip_crowns = render::illumination_preset(render_opts.illumination).bare_trees;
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
        v.plan.best >= 0 && !v.stack.memories()[0].empty()) {
      snap.taken = true;
      snap.T_world_body = v.T_world_body;
      snap.best = v.plan.best;
      for (std::size_t i = 0; i < library.size(); ++i) {
        std::vector<core::Vec3> w;
        for (const auto& q : library[i].resample(0.25)) w.push_back(v.plan.T_local_start * q);
        snap.fan.push_back(w);
        snap.in_collision.push_back(v.plan.scores[i].in_collision);
      }
      for (const auto& m : v.stack.memories()[0].points()) snap.points.push_back(m.p_local);
    }
    if (v.perceived && static_cast<int>(examples.size()) < n_examples &&
        v.distance_m >= next_example_m) {
      next_example_m += flight.distance_m / n_examples;
      DepthExample ex;
      ex.distance_m = v.distance_m;
      const core::Pose T_world_camera = last_truth.T_world_body * camera.T_body_camera();
      const world::Forest& f =
          forest.source->around(last_truth.T_world_body.translation().head<2>());
      const auto frame = truth_renderer->render(f, camera, T_world_camera);
      const auto labels = perception::patch_depth_labels(frame.depth_m, grid, s.stack.depth_labels);
      ex.truth_m = cv::Mat(grid.rows(), grid.cols(), CV_32F);
      std::copy(labels.begin(), labels.end(), ex.truth_m.ptr<float>());
      ex.image_bgr = frame.bgr;
      const perception::DepthMaps& maps = v.stack.last_depth();
      ex.nominal_m = maps.nominal.clone();
      if (e.perception == "monocular") {
        ex.near_m = maps.near.clone();
        ex.far_m = maps.far.clone();
      }
      examples.push_back(std::move(ex));
    }
    if (progress && v.distance_m >= next_progress_m) {
      progress(v.distance_m, flight.distance_m);
      next_progress_m = v.distance_m + 10.0;
    }
  };

  const sim::FlightResult result = sim::fly(*forest.source, *eyes, rig, flight_stack, flight,
                                            vehicle, s.encounters, e.seed, hooks);
  if (progress) progress(result.distance_m, flight.distance_m);

  const auto& n = result.encounters;
  json j;
  j["scenario"] = e.scenario;
  j["perception"] = e.perception;
  j["predictions"] = e.predictions;
  j["pose"] = e.pose;
  j["vehicle"] = e.vehicle;
  j["forest"] = forest.description;
  j["illumination"] = render_opts.illumination;
  j["speed_m_s"] = so.pursuit.max_speed_m_s;
  j["seed"] = e.seed;
  j["distance_m"] = result.distance_m;
  j["time_s"] = result.time_s;
  j["timed_out"] = result.timed_out;
  j["crossings"] = result.crossings;
  j["interventions"] = result.interventions.size();
  j["mean_distance_between_interventions_m"] = result.mean_distance_between_interventions_m();
  j["trees_encountered"] = n.encountered;
  j["trees_avoided"] = n.avoided;
  j["trees_avoided_pct"] = n.avoided_pct();
  j["large_trees_avoided_pct"] = n.large_avoided_pct();
  j["small_trees_avoided_pct"] = n.small_avoided_pct();
  j["large_trees_encountered"] = n.large_encountered;
  j["large_trees_avoided"] = n.large_avoided;
  j["small_trees_encountered"] = n.small_encountered;
  j["small_trees_avoided"] = n.small_avoided;
  json failures = {{"large_tree", 0}, {"thin_tree", 0}, {"foliage", 0}, {"narrow_fov", 0}};
  for (const auto& iv : result.interventions) {
    if (failures.contains(iv.failure)) failures[iv.failure] = failures[iv.failure].get<int>() + 1;
  }
  j["failures"] = failures;
  j["replan_ms_p50"] = result.replan_ms_quantile(0.5);
  j["replan_ms_p99"] = result.replan_ms_quantile(0.99);
  j["perception_ms_p50"] = result.perception_ms_quantile(0.5);
  j["perception_ms_p99"] = result.perception_ms_quantile(0.99);
  j["perception_rate_hz"] = so.perception_rate_hz;
  j["replan_rate_hz"] = 1.0 / so.planner.replan_period_s;
  j["realtime_factor"] = result.wall_s > 0 ? result.time_s / result.wall_s : 0.0;
  if (e.pose == "flow") {
    j["flow_pose_frames"] = rig.frames();
    j["flow_pose_ok_share"] = result.odometry_ok_share;
    // Drift: mean over the trajectory of the horizontal error of the estimate.
    double err = 0;
    for (const auto& p : result.trajectory) {
      err +=
          (p.T_world_body_estimate.translation() - p.T_world_body.translation()).head<2>().norm();
    }
    j["pose_error_mean_m"] = result.trajectory.empty() ? 0.0 : err / result.trajectory.size();
  }
  if (predictor) j["depth_groups"] = predictor->model().layout().groups.size();

  EpisodeOutcome outcome;
  auto stage = [&](const std::string& name) {
    outcome.files.push_back(name);
    return out.path() / name;
  };
  std::ofstream(stage("summary.json")) << j.dump(2) << "\n";
  {
    std::ofstream csv(stage("trajectory.csv"));
    csv << "t_s,x_m,y_m,z_m,yaw_deg,x_est_m,y_est_m,z_est_m,yaw_est_deg\n";
    for (const auto& p : result.trajectory) {
      csv << p.t_s << "," << csv_pose(p.T_world_body) << "," << csv_pose(p.T_world_body_estimate)
          << "\n";
    }
  }
  write_events(stage("events.csv"), result);

  // Overhead: the forest under the whole path (rebuilt from the generator when unbounded).
  const world::Rect box = path_box(result, 8.0);
  std::optional<world::Forest> generated;  // a bounded source holds its forest already
  if (!forest.bounded) {
    auto gen = s.generator;
    if (e.density_per_m2 > 0) gen.density_per_m2 = e.density_per_m2;
    world::WorldSpec view;
    view.seed = e.seed;
    view.ground = s.ground;
    view.tree_shape = s.tree;
    view.stems = world::ForestGenerator(gen, e.seed).stems_in(box);
    generated = world::build_forest(view);
  }
  const world::Forest& seen =
      generated ? *generated : forest.source->around(core::Vec2(box.min_x, box.min_y));
  core::write_image(stage("overhead.png").string(), draw_overhead(seen, box, result));
  if (snap.taken) {
    const world::Forest& f = forest.source->around(snap.T_world_body.translation().head<2>());
    core::write_image(stage("snapshot.png").string(), draw_snapshot(f, snap));
  }
  if (!examples.empty()) {
    core::write_image(stage("depth_examples.png").string(),
                      draw_depth_examples(examples, s.depth.max_depth_m));
  }
  out.commit();
  outcome.summary = std::move(j);
  return outcome;
}

}  // namespace thicket::app
