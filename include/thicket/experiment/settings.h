// Every component's options, bound to the dotted keys of the configuration
// (`thicket config dump` lists them; config/*.yml holds the defaults, one file per module).
#pragma once

#include "thicket/control/pure_pursuit.h"
#include "thicket/core/camera.h"
#include "thicket/core/config.h"
#include "thicket/experiment/dataset.h"
#include "thicket/odometry/flow_odometry.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/feature_set.h"
#include "thicket/perception/patch_grid.h"
#include "thicket/perception/patch_labels.h"
#include "thicket/perception/stereo.h"
#include "thicket/planning/fading_memory.h"
#include "thicket/planning/planner.h"
#include "thicket/planning/points.h"
#include "thicket/planning/trajectory_library.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/eval_paths.h"
#include "thicket/sim/failure_analysis.h"
#include "thicket/sim/flight_loop.h"
#include "thicket/sim/flow_pose.h"
#include "thicket/sim/imu.h"
#include "thicket/sim/quadrotor.h"
#include "thicket/sim/rover.h"
#include "thicket/sim/sonar.h"
#include "thicket/sim/training_flight.h"
#include "thicket/world/generator.h"
#include "thicket/world/ground.h"
#include "thicket/world/point_cloud.h"
#include "thicket/world/streaming_forest.h"
#include "thicket/world/tree.h"

namespace thicket::experiment {

struct Settings {
  world::ForestGeneratorOptions generator;
  world::TreeShapeOptions tree;
  world::GroundOptions ground;
  world::StreamingForestOptions streaming;
  world::PointObstacleOptions point_obstacles;  // world.point_obstacles: PLY virtual obstacles
  render::RenderOptions render;
  core::CameraOptions front_camera = default_front_camera();
  core::CameraOptions down_camera = default_down_camera();
  sim::ImuOptions imu;
  sim::SonarOptions sonar;
  sim::QuadrotorOptions quadrotor;
  sim::RoverOptions rover;
  perception::PatchGridOptions patch_grid;
  sim::TrainingFlightOptions training_flight;
  DatasetOptions dataset;
  perception::FeatureOptions features;  // perception.flow, .radon, ... (one key set per group)
  perception::TreeClassifierOptions tree_classifier;
  perception::PatchLabelOptions labels;
  perception::DepthModelOptions depth;
  perception::StereoOptions stereo;
  odometry::FlowOdometryOptions odometry_flow;  // odometry.flow.*
  sim::EvalPathOptions odometry_eval;           // experiment.odometry_eval.*: its paths

  planning::TrajectoryLibraryOptions library;  // planning.library
  planning::ProjectionOptions projection;      // planning.points
  planning::FadingMemoryOptions memory;        // planning.memory
  planning::PlannerOptions planner;            // planning.planner
  control::PurePursuitOptions pursuit;         // control.pursuit
  // sim.flight: the closed loop of thicket fly. Its speed_m_s is not a key: the cruise speed
  // is control.pursuit.max_speed_m_s (build_episode copies it in).
  sim::FlightOptions flight;
  sim::EncounterOptions encounters;            // sim.encounters: trees encountered / avoided
  sim::KnownObstaclesOptions known_obstacles;  // sim.known_obstacles: perfect obstacle points
  sim::FlowPoseOptions flow_pose;              // sim.flow_pose: --pose flow in the loop
  sim::FailureOptions failures;                // sim.failures: classes of interventions

  static core::CameraOptions default_front_camera();
  static core::CameraOptions default_down_camera();
};

// Binds every field of `s` into `schema` (which must not outlive `s`).
void describe(core::ConfigSchema& schema, Settings& s);

// The keys under `section` ("" for all) as a table or as YAML with a header comment;
// throws core::InputError for an unknown section.
std::string dump_config(const core::ConfigSchema& schema, const std::string& section, bool as_yaml);

// The modules whose keys make one file each in config/.
const std::vector<std::string>& config_sections();

}  // namespace thicket::experiment
