// thicket fly: one closed-loop episode (thicket/experiment/episode.h) with its outputs in --out.
#include <iomanip>
#include <sstream>

#include "commands.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/progress.h"
#ifdef THICKET_HAVE_ROS
#include "thicket_ros/ros_world.h"
#endif

namespace thicket::app {
namespace fs = std::filesystem;

void cmd_fly(const Settings& s, const Common& c, const FlyArgs& a) {
  using namespace experiment;
  EpisodeSpec spec;
  spec.scenario = parse_mode<Scenario>("--scenario", a.scenario);
  spec.perception = parse_mode<PerceptionMode>("--perception", a.perception);
  spec.predictions = parse_mode<Predictions>("--predictions", a.predictions);
  spec.pose = parse_mode<PoseSource>("--pose", a.pose);
  spec.vehicle = parse_mode<Vehicle>("--vehicle", a.vehicle);
  spec.world_path = a.world_path;
  spec.stem_map_path = a.stem_map_path;
  spec.virtual_obstacles_path = a.virtual_obstacles_path;
  spec.model_path = a.model_path;
  spec.seed = c.seed;
  const EpisodeSpec e = resolve_spec(spec, a.given);
  // One thread: OpenCV runs its loops on this one (the realtime factor is one core's).
  const core::OpenCvThreads threads(a.threads <= 1 ? 0 : a.threads);
  const fs::path dir = c.out.empty() ? fs::path("flight") : fs::path(c.out);
  const std::vector<NamedInput> inputs{
      {"--world", a.world_path},
      {"--stem-map", a.stem_map_path},
      {"--virtual-obstacles", a.virtual_obstacles_path},
      {"--model", a.model_path.empty() ? std::string(experiment::kDefaultModelPath) : a.model_path},
      {"--config", c.config_path}};
  refuse_output_over_inputs(dir.string(), inputs);
  std::ostringstream head;
  head << "flying " << (e.scenario == Scenario::kNone ? "" : mode_name(e.scenario) + ": ")
       << mode_name(e.vehicle) << ", " << mode_name(e.perception)
       << (e.perception == PerceptionMode::kMonocular ? " (" + mode_name(e.predictions) + ")" : "")
       << ", pose " << mode_name(e.pose);
  say(c, head.str());
  EpisodeIo io;
  std::unique_ptr<sim::FlightRecorder> recorder;
#ifdef THICKET_HAVE_ROS
  if (a.ros) {
    const stack::LatencyOptions& l = s.latency;
    if (l.compute_slowdown > 0 || l.compute_fixed_s > 0 || l.transport_s > 0) {
      std::cerr << "thicket: warning: --ros: sim.latency is not modelled (the node's stack takes "
                   "the time it takes); set its keys to 0 to compare with an in-process flight\n";
    }
    io.remote_stack = [](const stack::FlightStackOptions& so) {
      return ros1::connect_flight_node(so);
    };
  }
  if (!a.bag_path.empty()) {
    core::check_output_file(a.bag_path);
    refuse_output_over_inputs(a.bag_path, inputs, "--bag");
    // The flight's folder is replaced whole at its end: a bag inside it would go with it.
    if (core::path_within(a.bag_path, dir)) {
      throw core::InputError("--bag " + a.bag_path + ": inside --out " + dir.string() +
                             ", which the flight replaces whole; choose another --bag");
    }
    recorder = ros1::open_bag_recorder(a.bag_path);
    io.recorder = recorder.get();
  }
#else
  if (a.ros || !a.bag_path.empty()) {
    throw core::InputError(std::string(a.ros ? "--ros" : "--bag") +
                           ": this thicket was built without ROS (install it with "
                           "scripts/install-deps.sh --ros, then rebuild)");
  }
#endif
  std::unique_ptr<core::Progress> bar;  // metres flown
  const auto outcome = run_episode(
      s, e, dir,
      [&](double flown_m, double total_m) {
        if (!bar) bar = std::make_unique<core::Progress>("fly (m)", std::size_t(total_m), !c.quiet);
        const auto m = static_cast<std::size_t>(std::min(flown_m, total_m));
        if (m > bar->done()) bar->advance(m - bar->done());
      },
      io);
  recorder.reset();
  bar.reset();
  const EpisodeSummary& m = outcome.summary;
  std::ostringstream line;
  line << std::fixed << std::setprecision(1) << m.progress_m << " m toward the goal (path "
       << m.path_m << " m, " << m.heading_away_s << " s heading away), " << m.interventions
       << " interventions (" << std::setprecision(2) << m.interventions_per_km << " per km, mean "
       << std::setprecision(1) << m.mean_distance_between_interventions_m << " m between), "
       << m.trees_encountered << " trees encountered, " << std::setprecision(2)
       << m.trees_avoided_pct << " % avoided (" << m.large_trees_avoided_pct << " % large, "
       << m.small_trees_avoided_pct << " % small); replan p50 " << std::setprecision(3)
       << m.replan_ms_p50 << " ms, perception p50 " << std::setprecision(1) << m.perception_ms_p50
       << " ms, realtime x" << m.realtime_factor;
  say(c, line.str());
  std::string files;
  for (const auto& f : outcome.files) files += (files.empty() ? "" : ",") + f;
  say(c, "wrote " + dir.string() + "/{" + files + "}" +
             (a.bag_path.empty() ? "" : " and " + a.bag_path));
}

}  // namespace thicket::app
