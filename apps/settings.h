// Every component's options, bound to the dotted keys of the configuration
// (`thicket config dump` lists them; config/*.yml holds the defaults, one file per module).
#pragma once

#include "thicket/core/camera.h"
#include "thicket/core/config.h"
#include "thicket/render/renderer.h"
#include "thicket/world/generator.h"
#include "thicket/world/ground.h"
#include "thicket/world/streaming_forest.h"
#include "thicket/world/tree.h"

namespace thicket::app {

struct Settings {
  world::ForestGeneratorOptions generator;
  world::TreeShapeOptions tree;
  world::GroundOptions ground;
  world::StreamingForestOptions streaming;
  render::RenderOptions render;
  core::CameraOptions front_camera = default_front_camera();
  core::CameraOptions down_camera = default_down_camera();

  static core::CameraOptions default_front_camera();
  static core::CameraOptions default_down_camera();
};

// Binds every field of `s` into `schema` (which must not outlive `s`).
void describe(core::ConfigSchema& schema, Settings& s);

// The modules whose keys make one file each in config/.
const std::vector<std::string>& config_sections();

}  // namespace thicket::app
