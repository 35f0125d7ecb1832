// One closed-loop episode of the whole system (Dey, Shankar, Zeng et al., secs. "Validation of
// Modules" and "Experiments"), shared by `thicket fly` and `thicket experiment`: built from the
// settings and the spec (the forest, the vehicle, the perception and pose modes, the flight
// stack), flown, summarised (thicket/experiment/episode_summary.h) and written atomically into
// one folder (thicket/experiment/episode_writers.h).
//
// The spec holds only the episode's modes, paths and seed; every number (speed, distance,
// density, feature budget, illumination) is a configuration key of the settings, so that
// --set, the shorthand flags of `thicket fly` and a plan's settings reach it the same way.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thicket/experiment/episode_modes.h"
#include "thicket/experiment/episode_summary.h"
#include "thicket/experiment/flight_pictures.h"
#include "thicket/experiment/settings.h"

namespace thicket::experiment {

// The depth model `make run` trains and `--model` defaults to (relative to the working folder).
inline constexpr const char* kDefaultModelPath = "out/model/depth.yml";

struct EpisodeSpec {
  Scenario scenario = Scenario::kNone;  // sets the modes below (resolve_spec)
  PerceptionMode perception = PerceptionMode::kKnownObstacles;
  Predictions predictions = Predictions::kDefault;  // depth modes: single or multiple maps
  PoseSource pose = PoseSource::kGroundtruth;
  Vehicle vehicle = Vehicle::kQuadrotor;
  std::string world_path;              // world file (else a generated forest)
  std::string stem_map_path;           // stem map CSV (else a generated forest)
  std::string virtual_obstacles_path;  // uav-hardware-in-the-loop: PLY or stem map CSV
  std::string model_path;              // depth model or selection folder ("": kDefaultModelPath)
  std::uint64_t seed = 1;              // forest, sensors and vehicle noise
  bool depth_examples = true;          // write depth_examples.png (depth modes)
};

// The spec with its scenario's modes applied and the default predictions made concrete;
// throws core::InputError for a combination that cannot be flown, naming the flag. A mode the
// scenario sets otherwise is refused when it is not its default, or when its flag is among
// `given_flags` ("--pose": given as its default value, which the spec cannot tell).
EpisodeSpec resolve_spec(const EpisodeSpec& spec, const std::vector<std::string>& given_flags = {});

// Every field by name (for records of what was flown).
nlohmann::json spec_to_json(const EpisodeSpec& spec);

// The episode's files that must exist (world, stem map, virtual obstacles, the depth model of
// the monocular mode), checked before any flying; core::InputError naming the missing one,
// `where` put before the message.
void check_episode_files(const EpisodeSpec& resolved, const std::string& where = "");

// Called now and then while flying: distance flown so far and the distance to fly.
using EpisodeProgress = std::function<void(double flown_m, double total_m)>;

// An episode built and ready to fly (build_episode).
struct EpisodeSetup;
struct EpisodeSetupDeleter {
  void operator()(EpisodeSetup* setup) const;
};
using EpisodeSetupPtr = std::unique_ptr<EpisodeSetup, EpisodeSetupDeleter>;

// The forest, perception, pose source, library and flight stack of a resolved spec; the
// cruise speed is control.pursuit.max_speed_m_s. core::InputError on bad input (a missing
// model or file).
EpisodeSetupPtr build_episode(const Settings& s, const EpisodeSpec& resolved);

// What a flight gave: the loop's record and the pictures taken on the way.
struct EpisodeFlight {
  sim::FlightResult result;
  Snapshot snapshot;                   // one replan seen from above
  std::vector<DepthExample> examples;  // depth modes: frames along the flight
};

// Where the flight stack runs and what records the flight (thicket fly --ros, --bag).
struct EpisodeIo {
  // A link to a stack outside this process, made from the stack's options (unset: the
  // episode's own stack, in this process).
  std::function<std::unique_ptr<sim::StackLink>(const stack::FlightStackOptions&)> remote_stack;
  sim::FlightRecorder* recorder = nullptr;  // sees every message, answer and true state
};

// Flies a built episode (single-threaded unless OpenCV's thread count says otherwise).
EpisodeFlight fly_episode(EpisodeSetup& setup, const EpisodeProgress& progress = {},
                          const EpisodeIo& io = {});

// The summary of a flown episode.
EpisodeSummary summarize_episode(const EpisodeSetup& setup, const EpisodeFlight& flight);

struct EpisodeOutcome {
  EpisodeSummary summary;          // as written to summary.json
  std::vector<std::string> files;  // written into the folder, by name
};

// Builds, flies, summarises and writes the spec into `out_dir` (built aside and renamed into
// place, so an interrupted episode leaves nothing): summary.json, trajectory.csv, events.csv,
// overhead.png, snapshot.png and, for depth modes, depth_examples.png. A non-empty folder that
// is not an earlier flight is refused before anything is flown.
EpisodeOutcome run_episode(const Settings& settings, const EpisodeSpec& spec,
                           const std::filesystem::path& out_dir,
                           const EpisodeProgress& progress = {}, const EpisodeIo& io = {});

}  // namespace thicket::experiment
