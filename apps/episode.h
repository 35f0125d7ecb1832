// One closed-loop episode of the whole system (Dey, Shankar, Zeng et al., secs. "Validation of
// Modules" and "Experiments"), shared by `thicket fly` and `thicket experiment`: the forest, the
// vehicle, the perception and pose modes and the flight stack are built from the settings and
// the spec, the flight is flown and its outputs are written atomically into one folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "settings.h"

namespace thicket::app {

// The depth model `make run` trains and `--model` defaults to (relative to the working folder).
inline constexpr const char* kDefaultModelPath = "out/model/depth.yml";

struct EpisodeSpec {
  std::string scenario;  // "" or one of scenario_names(); sets the modes
  std::string perception =
      "known-obstacles";                 // known-obstacles|groundtruth-depth|stereo-depth|monocular
  std::string predictions = "multiple";  // single|multiple (depth modes)
  std::string pose = "groundtruth";      // groundtruth|flow
  std::string vehicle = "quadrotor";     // quadrotor|rover
  std::string world_path;                // world file (else a generated forest)
  std::string stem_map_path;             // stem map CSV (else a generated forest)
  std::string virtual_obstacles_path;    // uav-hardware-in-the-loop: PLY or stem map CSV
  std::string model_path;                // depth model ("" : kDefaultModelPath)
  std::string illumination;              // render preset ("" : render.illumination)
  double density_per_m2 = 0;             // generated forests (0: world.generator's)
  double speed_m_s = 0;                  // cruise speed (0: sim.flight.speed_m_s)
  double distance_m = 0;                 // distance to fly (0: sim.flight.distance_m)
  double budget_ms = 0;                  // feature budget of the predictor (0: all groups)
  std::uint64_t seed = 1;                // forest, sensors and vehicle noise
  bool depth_examples = true;            // write depth_examples.png (depth modes)
};

const std::vector<std::string>& scenario_names();

// The spec with its scenario's modes applied (fields the scenario fixes are overwritten),
// every name checked; throws core::InputError naming the flag and the choices.
EpisodeSpec resolve_spec(const EpisodeSpec& spec);

// Every field by name (for records of what was flown).
nlohmann::json spec_to_json(const EpisodeSpec& spec);

// Called now and then while flying: distance flown so far and the distance to fly.
using EpisodeProgress = std::function<void(double flown_m, double total_m)>;

struct EpisodeOutcome {
  nlohmann::json summary;          // as written to summary.json
  std::vector<std::string> files;  // written into the folder, by name
};

// Flies the resolved spec and writes into `out_dir` (built aside and renamed into place, so an
// interrupted episode leaves nothing): summary.json, trajectory.csv, events.csv, overhead.png,
// snapshot.png and, for depth modes, depth_examples.png. Single-threaded unless OpenCV's
// thread count says otherwise. Throws core::InputError on bad input (a missing model or file).
EpisodeOutcome run_episode(const Settings& settings, const EpisodeSpec& spec,
                           const std::filesystem::path& out_dir,
                           const EpisodeProgress& progress = {});

}  // namespace thicket::app
