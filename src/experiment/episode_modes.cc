#include "thicket/experiment/episode_modes.h"

#include "thicket/core/errors.h"

namespace thicket::experiment {

template <>
const std::vector<std::pair<Scenario, std::string>>& mode_names<Scenario>() {
  static const std::vector<std::pair<Scenario, std::string>> names{
      {Scenario::kNone, ""},
      {Scenario::kRoverStereo, "rover-stereo"},
      {Scenario::kRoverMonocular, "rover-monocular"},
      {Scenario::kUavKnownObstacles, "uav-known-obstacles"},
      {Scenario::kUavHardwareInTheLoop, "uav-hardware-in-the-loop"},
      {Scenario::kWholeSystem, "whole-system"}};
  return names;
}

template <>
const std::vector<std::pair<PerceptionMode, std::string>>& mode_names<PerceptionMode>() {
  static const std::vector<std::pair<PerceptionMode, std::string>> names{
      {PerceptionMode::kKnownObstacles, "known-obstacles"},
      {PerceptionMode::kGroundtruthDepth, "groundtruth-depth"},
      {PerceptionMode::kStereoDepth, "stereo-depth"},
      {PerceptionMode::kMonocular, "monocular"},
      {PerceptionMode::kBlind, "blind"}};
  return names;
}

template <>
const std::vector<std::pair<Predictions, std::string>>& mode_names<Predictions>() {
  static const std::vector<std::pair<Predictions, std::string>> names{
      {Predictions::kDefault, ""},
      {Predictions::kSingle, "single"},
      {Predictions::kMultiple, "multiple"}};
  return names;
}

template <>
const std::vector<std::pair<PoseSource, std::string>>& mode_names<PoseSource>() {
  static const std::vector<std::pair<PoseSource, std::string>> names{
      {PoseSource::kGroundtruth, "groundtruth"}, {PoseSource::kFlow, "flow"}};
  return names;
}

template <>
const std::vector<std::pair<Vehicle, std::string>>& mode_names<Vehicle>() {
  static const std::vector<std::pair<Vehicle, std::string>> names{
      {Vehicle::kQuadrotor, "quadrotor"}, {Vehicle::kRover, "rover"}};
  return names;
}

template <typename Mode>
Mode parse_mode(const std::string& flag, const std::string& text) {
  std::string list;
  for (const auto& [m, n] : mode_names<Mode>()) {
    if (n == text) return m;
    if (!n.empty()) list += (list.empty() ? "" : ", ") + n;
  }
  throw core::InputError(flag + " " + text + ": expected one of " + list);
}

template Scenario parse_mode<Scenario>(const std::string&, const std::string&);
template PerceptionMode parse_mode<PerceptionMode>(const std::string&, const std::string&);
template Predictions parse_mode<Predictions>(const std::string&, const std::string&);
template PoseSource parse_mode<PoseSource>(const std::string&, const std::string&);
template Vehicle parse_mode<Vehicle>(const std::string&, const std::string&);

bool depth_mode(PerceptionMode m) {
  return m != PerceptionMode::kKnownObstacles && m != PerceptionMode::kBlind;
}

}  // namespace thicket::experiment
