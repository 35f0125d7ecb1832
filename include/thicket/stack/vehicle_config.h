// A vehicle's flight stack from one configuration file: what the ROS node reads from ~config
// and what a program of one's own reads to fly the stack (docs/library.md). The file holds the
// flight stack's keys (stack.*, perception.patch_grid, perception.labels, the feature groups
// perception.*, planning.*, control.pursuit, odometry.flow) and the cameras' models
// (render.front_camera.*, render.down_camera.*), read by the same strict rules as thicket's
// --config: an unknown or misspelt key, or a broken rule, is a core::ConfigError naming the
// key and the file. Keys of the simulator (world.*, sim.*, render's other keys) are refused:
// a vehicle flies the real world, not a simulated one.
#pragma once

#include <memory>
#include <string>

#include "thicket/core/camera.h"
#include "thicket/perception/feature_set.h"
#include "thicket/planning/trajectory_library.h"
#include "thicket/stack/flight_stack.h"
#include "thicket/stack/flight_stack_options.h"

namespace thicket::stack {

struct VehicleConfig {
  // stack.perception and stack.pose have no keys: make_flight_stack takes them, for the
  // sensors the vehicle has.
  FlightStackOptions stack;
  planning::TrajectoryLibraryOptions library;  // planning.library
  perception::FeatureOptions features;         // perception.* (monocular depth)
  core::CameraOptions front_camera = core::default_front_camera();
  core::CameraOptions down_camera = core::default_down_camera();
};

// `path` "" gives the defaults.
VehicleConfig load_vehicle_config(const std::string& path);
// Every key of a vehicle's configuration as YAML that load_vehicle_config reads back, with the
// values `path` gives (the defaults for "") and each key's description (thicket config
// vehicle). Throws as load_vehicle_config does.
std::string vehicle_config_yaml(const std::string& path);

// The flight stack `config` describes, perceiving with `perception` and placing itself with
// `pose`: its trajectory library built, and for monocular perception the depth model read
// from `model_path` (thicket depth train). Throws core::InputError naming the model file when
// monocular perception has no model, or the model does not fit config.features or the front
// camera's image size.
std::unique_ptr<FlightStack> make_flight_stack(const VehicleConfig& config,
                                               PerceptionMode perception, PoseSource pose,
                                               const std::string& model_path = "");

}  // namespace thicket::stack
