#include "settings.h"

namespace thicket::app {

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

void describe(core::ConfigSchema& schema, Settings& s) {
  world::describe(schema, "world.generator", s.generator);
  world::describe(schema, "world.tree", s.tree);
  world::describe(schema, "world.ground", s.ground);
  world::describe(schema, "world.streaming", s.streaming);
  render::describe(schema, "render", s.render);
  core::describe(schema, "render.front_camera", s.front_camera);
  core::describe(schema, "render.down_camera", s.down_camera);
}

const std::vector<std::string>& config_sections() {
  static const std::vector<std::string> sections{"world", "render"};
  return sections;
}

}  // namespace thicket::app
