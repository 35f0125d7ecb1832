// The episode's spec: scenarios, the checks of a combination and its record.
#include <algorithm>
#include <filesystem>

#include "thicket/core/errors.h"
#include "thicket/experiment/episode.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

json spec_to_json(const EpisodeSpec& s) {
  return {{"scenario", mode_name(s.scenario)},
          {"perception", mode_name(s.perception)},
          {"predictions", mode_name(s.predictions)},
          {"pose", mode_name(s.pose)},
          {"vehicle", mode_name(s.vehicle)},
          {"world_path", s.world_path},
          {"stem_map_path", s.stem_map_path},
          {"virtual_obstacles_path", s.virtual_obstacles_path},
          {"model_path", s.model_path},
          {"depth_examples", s.depth_examples}};
}

namespace {

// A mode the scenario sets, given otherwise (not left at its default, or its flag given) in
// `spec`: refused, not overwritten without a word.
template <typename Mode>
void check_scenario_mode(const EpisodeSpec& spec, const std::vector<std::string>& given_flags,
                         Mode given, Mode fallback, Mode scenario_sets, const char* flag) {
  const bool named = std::find(given_flags.begin(), given_flags.end(), flag) != given_flags.end();
  if ((named || given != fallback) && given != scenario_sets) {
    throw core::InputError("--scenario " + mode_name(spec.scenario) + " sets " + flag + " " +
                           mode_name(scenario_sets) + "; " + flag + " " + mode_name(given) +
                           " contradicts it (leave " + flag + " out, or give no scenario)");
  }
}

}  // namespace

EpisodeSpec resolve_spec(const EpisodeSpec& spec, const std::vector<std::string>& given_flags) {
  EpisodeSpec e = spec;
  switch (e.scenario) {
    case Scenario::kNone:
      break;
    case Scenario::kRoverStereo:
      e.vehicle = Vehicle::kRover;
      e.perception = PerceptionMode::kStereoDepth;
      break;
    case Scenario::kRoverMonocular:
      e.vehicle = Vehicle::kRover;
      e.perception = PerceptionMode::kMonocular;
      break;
    case Scenario::kUavKnownObstacles:
    case Scenario::kUavHardwareInTheLoop:
      e.vehicle = Vehicle::kQuadrotor;
      e.perception = PerceptionMode::kKnownObstacles;
      break;
    case Scenario::kWholeSystem:
      e.vehicle = Vehicle::kQuadrotor;
      e.perception = PerceptionMode::kMonocular;
      e.predictions = Predictions::kMultiple;
      e.pose = PoseSource::kFlow;
      break;
  }
  if (spec.scenario != Scenario::kNone) {
    const EpisodeSpec fallback;
    const auto& g = given_flags;
    check_scenario_mode(spec, g, spec.perception, fallback.perception, e.perception,
                        "--perception");
    check_scenario_mode(spec, g, spec.vehicle, fallback.vehicle, e.vehicle, "--vehicle");
    check_scenario_mode(spec, g, spec.pose, fallback.pose, e.pose, "--pose");
    check_scenario_mode(spec, g, spec.predictions, fallback.predictions, e.predictions,
                        "--predictions");
  }
  if (e.predictions == Predictions::kDefault) {
    e.predictions =
        e.perception == PerceptionMode::kMonocular ? Predictions::kMultiple : Predictions::kSingle;
  }
  if (e.predictions == Predictions::kMultiple && e.perception != PerceptionMode::kMonocular) {
    throw core::InputError("--predictions multiple needs --perception monocular (the depth " +
                           std::string("model's error table makes the near and far maps); ") +
                           mode_name(e.perception) + " gives one map");
  }
  if (!e.world_path.empty() && !e.stem_map_path.empty()) {
    throw core::InputError("--world and --stem-map: give one of them");
  }
  return e;
}

void check_episode_files(const EpisodeSpec& spec, const std::string& where) {
  const auto need = [&](const std::string& path, const std::string& what,
                        const std::string& hint = "") {
    if (!path.empty() && !fs::exists(path)) {
      throw core::InputError(where + what + " " + path + " not found (" + hint +
                             "relative paths are taken from the working folder " +
                             fs::current_path().string() + ")");
    }
  };
  need(spec.world_path, "world_path");
  need(spec.stem_map_path, "stem_map_path");
  need(spec.virtual_obstacles_path, "virtual_obstacles_path");
  if (spec.perception == PerceptionMode::kMonocular) {
    if (spec.model_path.empty()) {
      need(kDefaultModelPath, "the default depth model", "make run trains it, or set model_path; ");
    } else {
      need(spec.model_path, "model_path");
    }
  }
}

}  // namespace thicket::experiment
