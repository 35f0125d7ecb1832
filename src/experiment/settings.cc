#include "thicket/experiment/settings.h"

#include <algorithm>
#include <sstream>

#include "thicket/core/errors.h"

namespace thicket::experiment {

core::CameraOptions Settings::default_front_camera() { return core::default_front_camera(); }

core::CameraOptions Settings::default_down_camera() { return core::default_down_camera(); }

// The front stream went to a base station for depth and the trajectory came back (Dey,
// Shankar, Zeng et al., sec. "System Overview"): 50 ms for the link there and back and 50 ms
// on the base station, fixed so that a flight is reproducible.
stack::LatencyOptions Settings::default_latency() {
  stack::LatencyOptions l;
  l.compute_fixed_s = 0.05;
  l.transport_s = 0.05;
  return l;
}

// A PlayStation Eye class camera, the paper's (docs/camera.md).
render::RenderOptions Settings::default_render() {
  render::RenderOptions r;
  r.camera.profile = "realistic";
  return r;
}

// A light breeze under the canopy: Dryden turbulence of 0.5 m/s and 1 m/s of mean wind
// across the world's x axis (docs/results.md, "The realistic world").
sim::QuadrotorOptions Settings::default_quadrotor() {
  sim::QuadrotorOptions q;
  q.gust_model = "dryden";
  q.gust_sigma_m_s = 0.5;
  q.mean_wind_m_s = {0, 1, 0};
  return q;
}

void describe(core::ConfigSchema& schema, Settings& s) {
  world::describe(schema, "world.generator", s.generator);
  world::describe(schema, "world.tree", s.tree);
  world::describe(schema, "world.ground", s.ground);
  world::describe(schema, "world.streaming", s.streaming);
  world::describe(schema, "world.point_obstacles", s.point_obstacles);
  world::describe(schema, "world.stem_map", s.stem_map);
  render::describe(schema, "render", s.render);
  core::describe(schema, "render.front_camera", s.front_camera);
  core::describe(schema, "render.down_camera", s.down_camera);
  sim::describe(schema, "sim.imu", s.imu);
  sim::describe(schema, "sim.sonar", s.sonar);
  sim::describe(schema, "sim.quadrotor", s.quadrotor);
  sim::describe(schema, "sim.rover", s.rover);
  sim::describe(schema, "sim.training_flight", s.training_flight);
  describe(schema, "sim.dataset", s.dataset);
  perception::describe(schema, "perception", s.features);
  perception::describe(schema, "perception.tree_classifier", s.tree_classifier);
  perception::describe(schema, "perception.depth", s.depth);
  perception::describe(schema, "perception.stereo", s.stereo);
  sim::describe(schema, "experiment.odometry_eval", s.odometry_eval);
  planning::describe(schema, "planning.library", s.library);
  stack::describe(schema, "stack", s.stack);
  schema.check("control.pursuit.max_speed_m_s", "<= 10 (the flight loop's cruise speed)",
               [&s] { return s.stack.pursuit.max_speed_m_s <= 10; });
  sim::describe(schema, "sim.flight", s.flight);
  sim::describe(schema, "sim.faults", s.flight.faults);
  stack::describe(schema, "sim.latency", s.latency);
  sim::describe(schema, "sim.encounters", s.encounters);
  sim::describe(schema, "sim.known_obstacles", s.known_obstacles);
  sim::describe(schema, "sim.sensor_rig", s.sensor_rig);
  sim::describe(schema, "sim.failures", s.failures);
}

const std::vector<std::string>& config_sections() {
  static const std::vector<std::string> sections{"world",      "render",   "sim",
                                                 "perception", "odometry", "planning",
                                                 "control",    "stack",    "experiment"};
  return sections;
}

}  // namespace thicket::experiment

namespace thicket::experiment {

std::string dump_config(const core::ConfigSchema& schema, const std::string& section,
                        bool as_yaml) {
  const auto& sections = config_sections();
  if (!section.empty() && std::find(sections.begin(), sections.end(), section) == sections.end()) {
    throw core::InputError("--section " + section +
                           ": expected one of world, render, sim, perception, odometry, "
                           "planning, control, stack, experiment");
  }
  if (!as_yaml) {
    std::string all = schema.dump(), out;
    if (section.empty()) return all;
    std::size_t start = 0;
    while (start < all.size()) {
      const std::size_t end = all.find('\n', start);
      const std::string line = all.substr(start, end - start + 1);
      if (line.rfind(section + ".", 0) == 0) out += line;
      start = end + 1;
    }
    return out;
  }
  std::ostringstream os;
  os << "# thicket defaults" << (section.empty() ? "" : " for ") << section
     << ", written by `thicket config dump --yaml" << (section.empty() ? "" : " --section ")
     << section
     << "`.\n# Every key: value  # description [unit] (rule). Pass with --config FILE.yml.\n"
     << schema.dump_yaml(section);
  return os.str();
}

}  // namespace thicket::experiment
