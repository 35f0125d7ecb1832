// The configuration of thicket_flight_node (~config): a thicket YAML file holding the flight
// stack's keys (stack.*, perception.patch_grid, perception.labels, the feature groups
// perception.*, planning.*, control.pursuit, odometry.flow) and the cameras' models
// (render.front_camera.*, render.down_camera.*), read by the same strict rules as thicket's
// --config: an unknown or misspelt key, or a broken rule, is a core::ConfigError naming the
// key and the file. Keys of the simulator (world.*, sim.*, render's other keys) are refused:
// the node flies a vehicle, not a simulated world.
#pragma once

#include <string>

#include "thicket/core/camera.h"
#include "thicket/perception/feature_set.h"
#include "thicket/planning/trajectory_library.h"
#include "thicket/stack/flight_stack_options.h"

namespace thicket::ros1 {

struct NodeConfig {
  stack::FlightStackOptions stack;
  planning::TrajectoryLibraryOptions library;
  perception::FeatureOptions features;
  core::CameraOptions front_camera = core::default_front_camera();
  core::CameraOptions down_camera = core::default_down_camera();
};

// `path` "" gives the defaults.
NodeConfig load_node_config(const std::string& path);

}  // namespace thicket::ros1
