// Every component's options, bound to the dotted keys of the configuration
// (`thicket config dump` lists them; config/*.yml holds the defaults, one file per module).
#pragma once

#include "thicket/core/camera.h"
#include "thicket/core/config.h"
#include "thicket/experiment/dataset.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/feature_set.h"
#include "thicket/perception/stereo.h"
#include "thicket/planning/trajectory_library.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/eval_paths.h"
#include "thicket/sim/failure_analysis.h"
#include "thicket/sim/flight_loop.h"
#include "thicket/sim/imu.h"
#include "thicket/sim/quadrotor.h"
#include "thicket/sim/rover.h"
#include "thicket/sim/sensor_rig.h"
#include "thicket/sim/sonar.h"
#include "thicket/sim/training_flight.h"
#include "thicket/stack/flight_stack_options.h"
#include "thicket/world/generator.h"
#include "thicket/world/ground.h"
#include "thicket/world/point_cloud.h"
#include "thicket/world/stem_map.h"
#include "thicket/world/streaming_forest.h"
#include "thicket/world/tree.h"

namespace thicket::experiment {

// The defaults are the realistic world (issue 14): the components' own defaults are the clean
// one (a perfect camera, calm air, no latency), for analytic tests and for a vehicle.
struct Settings {
  world::ForestGeneratorOptions generator;
  world::TreeShapeOptions tree;
  world::GroundOptions ground;
  world::StreamingForestOptions streaming;
  world::PointObstacleOptions point_obstacles;  // world.point_obstacles: PLY virtual obstacles
  world::StemMapOptions stem_map;  // world.stem_map: multi-stem trees of a measured plot
  render::RenderOptions render = default_render();  // the realistic camera
  core::CameraOptions front_camera = default_front_camera();
  core::CameraOptions down_camera = default_down_camera();
  sim::ImuOptions imu;
  sim::SonarOptions sonar;
  sim::QuadrotorOptions quadrotor = default_quadrotor();  // a light breeze
  sim::RoverOptions rover;
  sim::TrainingFlightOptions training_flight;
  DatasetOptions dataset;
  perception::FeatureOptions features;  // perception.flow, .radon, ... (one key set per group)
  perception::TreeClassifierOptions tree_classifier;
  perception::DepthModelOptions depth;
  perception::StereoOptions stereo;
  sim::EvalPathOptions odometry_eval;  // experiment.odometry_eval.*: its paths

  planning::TrajectoryLibraryOptions library;  // planning.library
  // stack.* and the keys of its components: perception.patch_grid, perception.labels,
  // planning.points, planning.memory, planning.planner, control.pursuit, odometry.flow.
  stack::FlightStackOptions stack;
  // sim.latency: perception's delay in a simulated flight (the stack's own default is none,
  // as on a vehicle); by default the paper's, docs/results.md "The realistic world".
  stack::LatencyOptions latency = default_latency();
  sim::FlightOptions flight;                   // sim.flight: the closed loop of thicket fly
  sim::EncounterOptions encounters;            // sim.encounters: trees encountered / avoided
  sim::KnownObstaclesOptions known_obstacles;  // sim.known_obstacles: perfect obstacle points
  sim::SensorRigOptions sensor_rig;            // sim.sensor_rig: IMU, sonar, downward camera
  sim::FailureOptions failures;                // sim.failures: classes of interventions

  static core::CameraOptions default_front_camera();
  static core::CameraOptions default_down_camera();
  static stack::LatencyOptions default_latency();
  static render::RenderOptions default_render();
  static sim::QuadrotorOptions default_quadrotor();
};

// Binds every field of `s` into `schema` (which must not outlive `s`).
void describe(core::ConfigSchema& schema, Settings& s);

// The keys under `section` ("" for all) as a table or as YAML with a header comment;
// throws core::InputError for an unknown section.
std::string dump_config(const core::ConfigSchema& schema, const std::string& section, bool as_yaml);

// The modules whose keys make one file each in config/.
const std::vector<std::string>& config_sections();

}  // namespace thicket::experiment
