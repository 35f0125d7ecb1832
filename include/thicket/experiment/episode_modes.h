// The modes of an episode (thicket/experiment/episode.h), by name as the command line and
// plan files spell them.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace thicket::experiment {

// A validation scenario of the paper (sec. "Validation of Modules"): fixes vehicle,
// perception and pose.
enum class Scenario {
  kNone,
  kRoverStereo,
  kRoverMonocular,
  kUavKnownObstacles,
  kUavHardwareInTheLoop,  // virtual obstacles fed to the planner
  kWholeSystem,           // quadrotor, monocular, multiple predictions, flow pose
};
// kBlind: perception off (no obstacle points), straight to the goal: the baseline every plan
// flies beside the system.
enum class PerceptionMode { kKnownObstacles, kGroundtruthDepth, kStereoDepth, kMonocular, kBlind };
enum class Predictions { kDefault, kSingle, kMultiple };  // kDefault: multiple for monocular
enum class PoseSource { kGroundtruth, kFlow };
enum class Vehicle { kQuadrotor, kRover };

// Every value with its name ("" for Scenario::kNone and Predictions::kDefault).
template <typename Mode>
const std::vector<std::pair<Mode, std::string>>& mode_names();

template <typename Mode>
const std::string& mode_name(Mode mode) {
  for (const auto& [m, n] : mode_names<Mode>()) {
    if (m == mode) return n;
  }
  static const std::string unknown = "?";
  return unknown;
}

// The mode called `text`; core::InputError "FLAG TEXT: expected one of ..." otherwise.
template <typename Mode>
Mode parse_mode(const std::string& flag, const std::string& text);

// Whether the perception mode turns depth images into points (and so has depth examples).
bool depth_mode(PerceptionMode m);

}  // namespace thicket::experiment
