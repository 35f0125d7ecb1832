#include "thicket/experiment/settings.h"

#include <algorithm>
#include <sstream>

#include "thicket/core/errors.h"

namespace thicket::experiment {

core::CameraOptions Settings::default_front_camera() {
  core::CameraOptions c;  // PlayStation Eye at QVGA, about 75 degrees horizontal
  c.mount_xyz_m = {0.10, 0.0, 0.0};
  return c;
}

core::CameraOptions Settings::default_down_camera() {
  core::CameraOptions c;
  c.mount_xyz_m = {0.0, 0.0, -0.05};
  c.mount_pitch_deg = 90.0;  // straight down, image top towards body forward
  return c;
}

namespace {

// sim::describe of FlightOptions without speed_m_s (a second key for the pursuit's bound).
// (Until sim::fly takes its speed from the pursuit options.)
void describe_flight(core::ConfigSchema& s, const std::string& p, sim::FlightOptions& o) {
  s.add(p + ".distance_m", &o.distance_m, "m", "the flight ends when this far has been flown")
      .min(0, true);
  s.add(p + ".flight_height_m", &o.flight_height_m, "m", "height above the ground held").min(0.3);
  s.add(p + ".control_rate_hz", &o.control_rate_hz, "Hz", "pure pursuit and vehicle step rate")
      .min(5)
      .max(1000);
  s.add(p + ".airframe_radius_m", &o.airframe_radius_m, "m",
        "a sphere this big touching a tree is a collision")
      .min(0.05);
  s.add(p + ".reset_back_m", &o.reset_back_m, "m",
        "after a collision with nothing clear ahead, back along the path this far")
      .min(0.5);
  s.add(p + ".pass_max_m", &o.pass_max_m, "m",
        "after a collision the pilot carries the vehicle at most this far past the obstacle")
      .min(0);
  s.add(p + ".pass_clearance_m", &o.pass_clearance_m, "m",
        "... to the first point where the airframe clears every tree by this")
      .min(0);
  s.add(p + ".altitude_gain_1_s", &o.altitude_gain_1_s, "1/s", "climb rate per m of height error")
      .min(0);
  s.add(p + ".timeout_factor", &o.timeout_factor, "", "give up after distance / speed times this")
      .min(1);
  s.add(p + ".crossing_margin_m", &o.crossing_margin_m, "m",
        "bounded forests: crossings start and end this far outside")
      .min(0);
  s.add(p + ".perception_rate_hz", &o.perception_rate_hz, "Hz",
        "front camera frames turned into obstacle points per second")
      .min(1)
      .max(60);
}

}  // namespace

void describe(core::ConfigSchema& schema, Settings& s) {
  world::describe(schema, "world.generator", s.generator);
  world::describe(schema, "world.tree", s.tree);
  world::describe(schema, "world.ground", s.ground);
  world::describe(schema, "world.streaming", s.streaming);
  world::describe(schema, "world.point_obstacles", s.point_obstacles);
  render::describe(schema, "render", s.render);
  core::describe(schema, "render.front_camera", s.front_camera);
  core::describe(schema, "render.down_camera", s.down_camera);
  sim::describe(schema, "sim.imu", s.imu);
  sim::describe(schema, "sim.sonar", s.sonar);
  sim::describe(schema, "sim.quadrotor", s.quadrotor);
  sim::describe(schema, "sim.rover", s.rover);
  perception::describe(schema, "perception.patch_grid", s.patch_grid);
  sim::describe(schema, "sim.training_flight", s.training_flight);
  describe(schema, "sim.dataset", s.dataset);
  perception::describe(schema, "perception", s.features);
  perception::describe(schema, "perception.tree_classifier", s.tree_classifier);
  perception::describe(schema, "perception.labels", s.labels);
  perception::describe(schema, "perception.depth", s.depth);
  perception::describe(schema, "perception.stereo", s.stereo);
  odometry::describe(schema, "odometry.flow", s.odometry_flow);
  sim::describe(schema, "experiment.odometry_eval", s.odometry_eval);
  planning::describe(schema, "planning.library", s.library);
  planning::describe(schema, "planning.points", s.projection);
  planning::describe(schema, "planning.memory", s.memory);
  planning::describe(schema, "planning.planner", s.planner);
  control::describe(schema, "control.pursuit", s.pursuit);
  schema.check("control.pursuit.max_speed_m_s", "<= 10 (the flight loop's cruise speed)",
               [&s] { return s.pursuit.max_speed_m_s <= 10; });
  describe_flight(schema, "sim.flight", s.flight);
  sim::describe(schema, "sim.encounters", s.encounters);
  sim::describe(schema, "sim.known_obstacles", s.known_obstacles);
  sim::describe(schema, "sim.flow_pose", s.flow_pose);
  sim::describe(schema, "sim.failures", s.failures);
}

const std::vector<std::string>& config_sections() {
  static const std::vector<std::string> sections{"world",    "render",   "sim",     "perception",
                                                 "odometry", "planning", "control", "experiment"};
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
                           "planning, control, experiment");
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
