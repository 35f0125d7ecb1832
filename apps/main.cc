// thicket: the command line of the project (README, docs/cli.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <iostream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/stack/vehicle_config.h"

using namespace thicket;

int main(int argc, char** argv) {
  core::clean_up_on_signals();  // no half-written .NAME.tmp-PID left by Ctrl-C or kill
  CLI::App app{
      "thicket: deliberative monocular flight through clutter, after Dey, Shankar, Zeng et al.,\n"
      "\"Vision and Learning for Deliberative Monocular Cluttered Flight\", on a simulated "
      "forest."};
  app.require_subcommand(1);
  app.fallthrough();
  app::Common common;
  app.add_option("--config", common.config_path, "YAML configuration (keys: thicket config dump)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", common.sets,
                 "Override one key, e.g. --set render.max_range_m=40 (repeatable)");
  std::string seed_text;
  app.add_option("--seed", seed_text,
                 "Seed of every random draw, an integer in [0, 2^64) (default 1)");
  app.add_option("--out", common.out, "Output file or folder (written atomically)");
  app.add_flag("--quiet", common.quiet, "Print nothing but errors");

  auto* config = app.add_subcommand("config", "Configuration");
  config->require_subcommand(1);
  bool as_yaml = false;
  auto* dump =
      config->add_subcommand("dump", "Print every key with its value, unit and description");
  dump->add_flag("--yaml", as_yaml, "As YAML that --config reads back");
  std::string section;
  dump->add_option("--section", section,
                   "Only keys under this section (world, render, sim, perception, odometry, "
                   "planning, control, stack, experiment)");
  std::string vehicle_path;
  auto* vehicle = config->add_subcommand(
      "vehicle",
      "Check a vehicle's configuration (the ROS node's ~config, docs/library.md): the flight "
      "stack's and the cameras' keys, read by the rules of --config, simulator keys refused; "
      "prints every key of it as YAML with the file's values");
  vehicle->add_option("file", vehicle_path, "The vehicle's YAML file")->required();

  auto* world_cmd = app.add_subcommand("world", "Forests: generate, import a stem map, show");
  world_cmd->require_subcommand(1);
  std::string density, extent = "100x100", stem_map;
  auto* generate = world_cmd->add_subcommand("generate", "Generate a forest into a world file");
  generate->add_option("--density", density,
                       "Trees per m^2 (default world.generator.density_per_m2)");
  generate->add_option("--extent", extent, "Area WxH in metres, x in [0, W], y in [-H/2, H/2]")
      ->capture_default_str();
  auto* import = world_cmd->add_subcommand("import", "Import a stem map (CSV) into a world file");
  import->add_option("--stem-map", stem_map, "Stem map CSV (x_m,y_m,dbh_m[,height_m])")->required();
  bool strict_stems = false;  // --strict: world.stem_map.strict
  const std::string strict_help =
      "Refuse stems of the stem map within world.stem_map.merge_within_m of each other\n"
      "instead of merging them into one tree (world.stem_map.strict)";
  import->add_flag("--strict", strict_stems, strict_help);

  app::WorldArgs wargs;
  auto add_world_args = [&](CLI::App* cmd) {
    cmd->add_option("--world", wargs.world_path, "World file (from world generate/import)");
    cmd->add_option("--stem-map", wargs.stem_map_path, "Stem map CSV, in place of --world");
    cmd->add_flag("--strict", strict_stems, strict_help);
  };
  double px_per_m = 0;
  auto* show = world_cmd->add_subcommand("show", "Draw a top view of a forest to a PNG");
  add_world_args(show);
  show->add_option("--px-per-m", px_per_m, "Scale (0: fit into 1600 px)");

  std::string camera = "front", pose = "0,0,1.5,0,0,0", illumination;
  bool stereo = false;
  auto* render_cmd = app.add_subcommand(
      "render",
      "Render one camera frame: rgb (as the camera delivers it at rest: render.camera.profile), "
      "depth, classes");
  add_world_args(render_cmd);
  render_cmd->add_option("--camera", camera, "front or down")->capture_default_str();
  render_cmd->add_option("--pose", pose, "Body pose x,y,z,yaw_deg,pitch_deg,roll_deg")
      ->capture_default_str();
  render_cmd->add_option("--illumination", illumination, "summer, winter, overcast or low-sun");
  render_cmd->add_flag("--stereo", stereo, "Also the right image of the stereo pair (right_*)");

  auto* demo =
      app.add_subcommand("demo", "The main job on defaults: a forest, its map, camera views");

  app::StereoArgs sargs;
  auto* stereo_cmd = app.add_subcommand(
      "stereo",
      "Disparity and depth of a rectified pair by semi-global matching (OpenCV StereoSGBM,\n"
      "options perception.stereo.*): writes disparity.pfm (px, +inf unknown), depth.pfm (m)\n"
      "and depth.png into --out DIR. `stereo eval` scores a disparity against ground truth.");
  stereo_cmd->require_subcommand(0, 1);
  stereo_cmd->add_option("--left", sargs.left, "Left rectified image (disparity is of this one)");
  stereo_cmd->add_option("--right", sargs.right, "Right rectified image");
  stereo_cmd->add_option("--calib", sargs.calib,
                         "Middlebury calib.txt (cam0, doffs, baseline in mm, width, height, "
                         "ndisp: the search range unless perception.stereo.num_disparities)");
  std::string disparity_path, gt_path;
  auto* stereo_eval = stereo_cmd->add_subcommand(
      "eval",
      "Middlebury measures of a disparity against ground truth, over pixels of known truth,\n"
      "into --out metrics.json: bad_2_pct (% of estimated pixels off by more than 2 px),\n"
      "avg_err_px (mean absolute error of those) and density (share with an estimate)");
  stereo_eval->add_option("--disparity", disparity_path, "Estimated disparity PFM (px)")
      ->required();
  stereo_eval->add_option("--gt", gt_path, "Ground-truth disparity PFM (px, +inf unknown)")
      ->required();

  app::FlowEvalArgs fargs;
  auto* flow_cmd = app.add_subcommand("flow", "Dense optical flow (options perception.flow.*)");
  flow_cmd->require_subcommand(1);
  auto* flow_eval = flow_cmd->add_subcommand(
      "eval",
      "End-point error and run time of the flow of a grey frame pair against .flo ground\n"
      "truth, into --out metrics.json: epe_px (over valid pixels), time_ms (flow only)");
  flow_eval->add_option("--prev", fargs.prev, "First frame")->required();
  flow_eval->add_option("--next", fargs.next, "Second frame")->required();
  flow_eval->add_option("--gt", fargs.gt, "Ground-truth forward flow, Middlebury .flo")->required();
  flow_eval->add_option("--invalid", fargs.invalid, "Mask PNG: non-zero pixels are left out");
  flow_eval->add_option("--method", fargs.method,
                        "farneback or dis (default perception.flow.method)");

  experiment::OdometryEvalArgs oargs;
  auto* odometry_cmd =
      app.add_subcommand("odometry", "Relative pose from the downward camera (odometry.*)");
  odometry_cmd->require_subcommand(1);
  auto* odometry_eval = odometry_cmd->add_subcommand(
      "eval",
      "Move the downward camera along a known path (flown, or carried by hand: walk) over\n"
      "rendered ground, run the flow odometry on the frames with the simulated gyro and sonar\n"
      "and score it into --out DIR: metrics.json (rpe_3s_pct: mean translation error over 3 s\n"
      "windows in % of the distance travelled; drift_pct: final error over path length;\n"
      "velocity_rmse_mps; updates_rejected_pct: updates without a measurement;\n"
      "features_ok_pct and measured_pct: updates measured by the features, and at all (or by\n"
      "the whole-image alignment); whole_image_pct and whole_image_ms_p50: how often that\n"
      "alignment ran and its cost; longest_unmeasured_s: the longest stretch the IMU carried or\n"
      "the velocity decayed; update_ms_p50), track.csv (each frame's quality) and tracks.png\n"
      "(true track red, estimate coloured by quality). Path shapes: experiment.odometry_eval.*");
  odometry_eval
      ->add_option("--ground", oargs.ground,
                   "procedural, or a ground image (e.g. an aerial forest tile) tiled at --gsd-m")
      ->capture_default_str();
  CLI::Option* gsd = odometry_eval
                         ->add_option("--gsd-m", oargs.gsd_m,
                                      "Metres per pixel of the ground image (not with procedural)")
                         ->capture_default_str();
  odometry_eval->add_option("--path", oargs.path, "figure8, walk or line")->capture_default_str();
  odometry_eval->add_option("--speed", oargs.speed_m_s, "Speed along the path (m/s)")
      ->capture_default_str();
  odometry_eval->add_option("--seconds", oargs.seconds, "Duration (s)")->capture_default_str();
  odometry_eval->add_option("--rate-hz", oargs.rate_hz, "Downward camera frame rate (Hz)")
      ->capture_default_str();
  odometry_eval->add_flag("--no-derotation", oargs.no_derotation,
                          "Leave the gyro's rotation in the flow (for comparison)");

  app::FlyArgs fly_args;
  std::string speed, distance, fly_budget_ms;
  auto* fly_cmd = app.add_subcommand(
      "fly",
      "Fly the closed loop toward +x through a generated forest, a world file or a stem map\n"
      "(crossing it again and again): the simulator renders the sensors for the flight stack\n"
      "(perception at stack.perception_rate_hz, the receding-horizon planner at\n"
      "1 / planning.planner.replan_period_s, pure pursuit, altitude on the sonar) and moves the\n"
      "quadrotor or the rover with its command. Collisions are interventions: recorded,\n"
      "classified, the vehicle carried past the obstacle (the pilot's override) and flown on.\n"
      "Writes summary.json,\n"
      "trajectory.csv, events.csv, overhead.png, snapshot.png and (depth modes)\n"
      "depth_examples.png into --out DIR");
  fly_cmd->add_option("--scenario", fly_args.scenario,
                      "A validation scenario of the paper (sets vehicle, perception, pose):\n"
                      "rover-stereo, rover-monocular, uav-known-obstacles,\n"
                      "uav-hardware-in-the-loop (needs --virtual-obstacles), whole-system\n"
                      "(quadrotor, monocular, multiple predictions, flow pose)");
  fly_cmd
      ->add_option("--perception", fly_args.perception,
                   "known-obstacles | groundtruth-depth | stereo-depth | monocular | blind\n"
                   "(blind: perception off, straight to the goal: the baseline)")
      ->capture_default_str();
  fly_cmd->add_option("--predictions", fly_args.predictions,
                      "single | multiple (monocular only: nominal, near, far; default multiple)");
  fly_cmd->add_option("--pose", fly_args.pose, "groundtruth | flow (downward-camera odometry)")
      ->capture_default_str();
  fly_cmd->add_option("--vehicle", fly_args.vehicle, "quadrotor | rover")->capture_default_str();
  fly_cmd->add_option("--model", fly_args.model_path,
                      std::string("Depth model file or selection folder (default ") +
                          experiment::kDefaultModelPath + ", trained by make run)");
  fly_cmd->add_option("--budget-ms", fly_budget_ms,
                      "Feature budget per frame, perception.depth.budget_ms (needs a selection\n"
                      "folder as --model)");
  fly_cmd->add_option("--illumination", illumination,
                      "summer | winter | overcast | low-sun (render.illumination)");
  CLI::Option* virtual_obstacles = fly_cmd->add_option(
      "--virtual-obstacles", fly_args.virtual_obstacles_path,
      "uav-hardware-in-the-loop: the planner's virtual obstacles, a stem map CSV or\n"
      "a PLY point cloud (x, y, z in metres)");
  CLI::Option* fly_world =
      fly_cmd->add_option("--world", fly_args.world_path, "World file (else generated)");
  fly_cmd
      ->add_option("--threads", fly_args.threads,
                   "Threads of the renderer and of the feature groups (1: one core, as the "
                   "realtime factor of the paper's figures)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  CLI::Option* fly_stem_map =
      fly_cmd->add_option("--stem-map", fly_args.stem_map_path, "Stem map CSV (else generated)");
  fly_cmd->add_flag("--strict", strict_stems, strict_help);
  fly_cmd
      ->add_option("--density", density,
                   "Trees per m^2 of the generated forest (world.generator.density_per_m2)")
      ->excludes(fly_world)
      ->excludes(fly_stem_map)
      ->excludes(virtual_obstacles);
  // The hardware-in-the-loop flight has no simulated forest: its obstacles are virtual.
  virtual_obstacles->excludes(fly_world)->excludes(fly_stem_map);
  fly_cmd->add_option("--speed", speed, "Cruise speed m/s (control.pursuit.max_speed_m_s)");
  fly_cmd->add_option("--distance", distance, "Distance to fly m (sim.flight.distance_m)");
  fly_cmd->add_flag("--ros", fly_args.ros,
                    "Fly a thicket_flight_node over ROS instead of the stack in this process:\n"
                    "the simulator publishes the sensors (and /clock) on the node's topics and\n"
                    "takes its cmd_vel, in lockstep (start the node with _lockstep:=true and the\n"
                    "same modes; ros/launch/sim_flight.launch does both)");
  fly_cmd->add_option("--bag", fly_args.bag_path,
                      "Record the flight into FILE.bag: sensor messages, lockstep markers, the\n"
                      "stack's cmd_vel, odom and status, and the true pose (ground_truth/odom)");

  app::ExperimentArgs exp_args;
  auto* experiment_cmd = app.add_subcommand(
      "experiment",
      "Reproduce the paper's experiments: fly every condition of a plan (episode modes, forest,\n"
      "speed) over its seeds into --out DIR/runs/<condition>/seed-<n>/ (runs already there are\n"
      "kept, so an interrupted experiment resumes), then write results.csv (one row per run),\n"
      "results.json and table.md (per condition: total distance, large, small and all trees\n"
      "avoided, mean distance between interventions, failure types, with 95 % confidence\n"
      "intervals) and plots (scripts/plot_experiment.py, matplotlib). Plans: config/experiments/,\n"
      "format in docs/cli.md. --config and --set apply to every condition; --set wins over\n"
      "the plan's settings");
  experiment_cmd
      ->add_option("--plan", exp_args.plan, "Plan file, e.g. config/experiments/paper.yml")
      ->required();
  experiment_cmd->add_option("--jobs", exp_args.jobs, "Episodes flown at once, one thread each")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  experiment_cmd->add_flag("--no-plots", exp_args.no_plots, "Only the tables");
  experiment_cmd->add_option("--shard", exp_args.shard,
                             "K/N: fly only shard K (0 to N-1) of N, balanced by estimated cost; "
                             "the tables wait for --merge (Slurm: scripts/slurm/)");
  experiment_cmd->add_flag("--merge", exp_args.merge,
                           "Check that every run is in --out (or a --from folder), flown with "
                           "this plan and configuration, and write the tables and plots");
  experiment_cmd->add_option("--from", exp_args.from,
                             "With --merge: shard folders whose runs are copied into --out");
  experiment_cmd
      ->add_option("--seeds", exp_args.seeds,
                   "N: fly seeds 1 to N instead of the plan's (a longer experiment: 40 seeds of "
                   "250 m are 10 km per condition); give it to every shard and to the merge")
      ->check(CLI::Range(1, 1000));
  experiment_cmd->add_flag("--list", exp_args.list,
                           "Print the runs (of --shard K/N; with --out, those not yet flown): "
                           "condition, seed, estimated cost in s, tab-separated");

  int frames = 100;
  std::string labels = "groundtruth", dataset_groups = "all";
  auto* dataset_cmd = app.add_subcommand("dataset", "Training data for the depth predictor");
  dataset_cmd->require_subcommand(1);
  auto* dataset_generate = dataset_cmd->add_subcommand(
      "generate",
      "Render frame pairs along training flights through generated forests (densities and\n"
      "illuminations cycled, sim.dataset.*), label each patch with its depth and cache the\n"
      "features of --groups into --out DIR (see docs/cli.md for the layout)");
  dataset_generate->add_option("--frames", frames, "Frame pairs to render")->capture_default_str();
  dataset_generate
      ->add_option("--labels", labels,
                   "groundtruth (simulator depth) or stereo (SGBM on the rendered "
                   "stereo pair, as the paper's Bumblebee)")
      ->capture_default_str();
  dataset_generate
      ->add_option("--groups", dataset_groups,
                   "Feature groups to cache: all, or a comma list of flow, radon, "
                   "structure_tensor, laws, hog, tree (a model of a budgeted prefix needs only "
                   "its groups; without flow, generation is about twice as fast)")
      ->capture_default_str();

  std::string data, model, regressor, groups = "all", prev_image, image;
  auto* depth_cmd = app.add_subcommand("depth", "Monocular depth prediction: train, eval, predict");
  depth_cmd->require_subcommand(1);
  auto* depth_train = depth_cmd->add_subcommand(
      "train",
      "Fit the depth regressor on a data set's cached features (the last tenth of its forests\n"
      "held out for early stopping and the error look-up table) into --out model.yml");
  depth_train->add_option("--data", data, "Data set folder (dataset generate)")->required();
  depth_train->add_option("--regressor", regressor,
                          "linear (ridge) or cls (calibrated least squares); default "
                          "perception.depth.regressor.kind");
  depth_train
      ->add_option("--groups", groups,
                   "Feature groups: all, or a comma list of flow, radon, "
                   "structure_tensor, laws, hog, tree")
      ->capture_default_str();
  auto* depth_eval = depth_cmd->add_subcommand(
      "eval",
      "Score a model on a data set's ground-truth labels into --out metrics.json: rmse_m,\n"
      "abs_rel, log10, delta_1_25, per_bin and near_miss_rate for the nominal, near and far\n"
      "interpretations");
  depth_eval->add_option("--model", model, "Model file (depth train)")->required();
  depth_eval->add_option("--data", data, "Data set folder")->required();
  auto* depth_predict = depth_cmd->add_subcommand(
      "predict",
      "Depth maps of one frame pair into --out DIR: nominal, near and far (.pfm metres at\n"
      "image size, .png colour) and overlay.png");
  depth_predict
      ->add_option("--model", model,
                   "Model file (depth train), or a selection folder (features select)")
      ->required();
  depth_predict->add_option("--prev", prev_image, "Previous frame (for optical flow)")->required();
  depth_predict->add_option("--image", image, "Current frame")->required();
  double budget_ms = -1;
  depth_predict
      ->add_option("--budget-ms", budget_ms,
                   "Feature time per frame: with a selection folder as --model, only the "
                   "groups of its longest prefix within it (default "
                   "perception.depth.budget_ms; 0: all groups)")
      ->check(CLI::Range(0.0, 1e6));

  std::string method = "omp", costs;
  int time_frames = 20, repeats = 3;
  auto* features_cmd = app.add_subcommand(
      "features", "Feature-group costs and budgeted selection (Hu, Grubb, Bagnell, Hebert 2014)");
  features_cmd->require_subcommand(1);
  auto* features_time = features_cmd->add_subcommand(
      "time",
      "Time each feature group per frame on this machine (median over --frames of the set's\n"
      "images x --repeats, one thread, thread CPU time so that other jobs on the cores do not\n"
      "inflate it; wall time is kept too) into --out (default DIR/costs.json)");
  features_time->add_option("--data", data, "Data set folder (dataset generate)")->required();
  features_time->add_option("--frames", time_frames, "Frames timed, spread over the set")
      ->capture_default_str();
  features_time->add_option("--repeats", repeats, "Runs of each group per frame")
      ->capture_default_str();
  auto* features_select = features_cmd->add_subcommand(
      "select",
      "Order the feature groups greedily by explained variance per millisecond (whitened\n"
      "groups; omp: gradient proxy, fr: refit) and train a depth model per prefix, into --out\n"
      "DIR: sequence.json, optimality.json (against the best subset per budget), sequence.png,\n"
      "prefix_K.yml");
  features_select->add_option("--data", data, "Data set folder (dataset generate)")->required();
  features_select->add_option("--method", method, "omp or fr")->capture_default_str();
  features_select->add_option("--costs", costs,
                              "Cost file (features time; default DIR/costs.json)");

  app::LibraryArgs largs;
  auto* library_cmd = app.add_subcommand("library", "Receding-horizon trajectory library");
  library_cmd->require_subcommand(1);
  auto* library_build = library_cmd->add_subcommand(
      "build",
      "Roll out the vehicle model's candidates (planning.library.*) and keep the most dispersed\n"
      "(Green and Kelly 2006) into --out library.yml, with library.png (overhead fan) and\n"
      "library_dispersion.csv (the dispersion after each pick, m^2)");
  library_build->add_option("--candidates", largs.candidates,
                            "Candidate count turn_rate_values^segments, e.g. 2401 = 7^4");
  library_build->add_option("--select", largs.select,
                            "Trajectories kept (default planning.library.select)");
  library_build->add_option("--length-m", largs.length_m,
                            "Arc length of each trajectory (default planning.library.length_m)");

  // Every subcommand's --help names the options of the whole program, which it takes too.
  const std::function<void(CLI::App*)> add_footer = [&](CLI::App* parent) {
    for (CLI::App* sub : parent->get_subcommands([](CLI::App*) { return true; })) {
      sub->footer(
          "Options of every subcommand (thicket --help): --config FILE.yml, --set KEY=VALUE "
          "(repeatable), --seed N, --out PATH, --quiet");
      add_footer(sub);
    }
  };
  add_footer(&app);

  // An empty value ("--distance ''") would leave the option at its default without a word.
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '\0') {
      std::cerr << "thicket: error: an empty argument"
                << (i > 1 ? std::string(" after ") + argv[i - 1] : std::string())
                << "; give a value or leave the option out\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (vehicle->parsed()) {
      if (!common.config_path.empty() || !common.sets.empty()) {
        throw core::InputError(
            "config vehicle reads its file alone: --config and --set do not "
            "apply to it");
      }
      std::cout << stack::vehicle_config_yaml(vehicle_path);
      return 0;
    }
    if (!seed_text.empty()) common.seed = app::parse_seed(seed_text);
    experiment::Settings settings;
    core::ConfigSchema schema;
    experiment::describe(schema, settings);
    if (!common.config_path.empty()) schema.load_file(common.config_path);
    for (const auto& s : common.sets) schema.set(s);
    // Shorthand flags: each is one key of the configuration, as --set would give it.
    const auto shorthand = [&](const std::string& value, const std::string& key,
                               const std::string& flag) {
      if (!value.empty()) schema.set(key + "=" + value, flag);
    };
    shorthand(density, "world.generator.density_per_m2", "--density");
    shorthand(speed, "control.pursuit.max_speed_m_s", "--speed");
    shorthand(distance, "sim.flight.distance_m", "--distance");
    shorthand(fly_budget_ms, "perception.depth.budget_ms", "--budget-ms");
    shorthand(illumination, "render.illumination", "--illumination");
    if (strict_stems) schema.set("world.stem_map.strict=true", "--strict");
    if (library_build->parsed()) app::apply_library_args(schema, settings, largs);
    schema.validate();

    if (dump->parsed()) {
      std::cout << experiment::dump_config(schema, section, as_yaml);
    } else if (generate->parsed()) {
      app::cmd_world_generate(settings, common, extent);
    } else if (import->parsed()) {
      app::cmd_world_import(settings, common, stem_map);
    } else if (show->parsed()) {
      app::cmd_world_show(settings, common, wargs, px_per_m);
    } else if (render_cmd->parsed()) {
      app::cmd_render(settings, common, wargs, camera, pose, stereo);
    } else if (demo->parsed()) {
      app::cmd_demo(settings, common);
    } else if (dataset_generate->parsed()) {
      app::cmd_dataset_generate(settings, common, frames, labels, dataset_groups);
    } else if (depth_train->parsed()) {
      app::cmd_depth_train(settings, common, data, regressor, groups);
    } else if (depth_eval->parsed()) {
      app::cmd_depth_eval(settings, common, model, data);
    } else if (depth_predict->parsed()) {
      app::cmd_depth_predict(settings, common, model, prev_image, image, budget_ms);
    } else if (features_time->parsed()) {
      app::cmd_features_time(settings, common, data, time_frames, repeats);
    } else if (features_select->parsed()) {
      app::cmd_features_select(settings, common, data, method, costs);
    } else if (stereo_eval->parsed()) {
      app::cmd_stereo_eval(common, disparity_path, gt_path);
    } else if (stereo_cmd->parsed()) {
      app::cmd_stereo(settings, common, sargs);
    } else if (flow_eval->parsed()) {
      app::cmd_flow_eval(settings, common, fargs);
    } else if (odometry_eval->parsed()) {
      if (gsd->count() > 0 && oargs.ground == "procedural") {
        throw core::InputError(
            "--gsd-m is the scale of a ground image; --ground procedural has "
            "its own (1 cm per texel)");
      }
      app::cmd_odometry_eval(settings, common, oargs);
    } else if (fly_cmd->parsed()) {
      for (const char* flag : {"--perception", "--predictions", "--pose", "--vehicle"}) {
        if (fly_cmd->get_option(flag)->count() > 0) fly_args.given.emplace_back(flag);
      }
      app::cmd_fly(settings, common, fly_args);
    } else if (experiment_cmd->parsed()) {
      app::cmd_experiment(settings, common, exp_args);
    } else if (library_build->parsed()) {
      app::cmd_library_build(settings, common);
    }
  } catch (const core::InputError& e) {
    std::cerr << "thicket: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // The file system refused (read-only, no space, not a folder): the user can act on it.
    std::cerr << "thicket: error: " << core::user_path(e.path1()).string() << ": "
              << e.code().message() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "thicket: internal error (please report): " << e.what() << "\n";
    return 1;
  }
  return 0;
}
