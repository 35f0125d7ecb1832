#include <filesystem>

#include "commands.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/experiment/world_loading.h"
#include "thicket/render/overhead.h"

namespace thicket::app {
namespace fs = std::filesystem;

// The main job on built-in defaults: a generated forest at the paper's high clutter, its
// overhead map, and what the front and downward cameras see from the start of a flight
// under every illumination preset.
void cmd_demo(const Settings& s, const Common& c) {
  world::WorldSpec spec;
  spec.seed = c.seed;
  spec.source = "demo generator";
  spec.extent = {0, -20, 60, 20};
  spec.ground = s.ground;
  spec.tree_shape = s.tree;
  spec.stems = world::ForestGenerator(s.generator, c.seed).stems_in(spec.extent);
  const world::Forest forest = world::build_forest(spec);
  experiment::fill_heights(spec, forest);

  const fs::path dir = c.out.empty() ? fs::path("out/demo") : fs::path(c.out);
  core::StagedFolder out(dir, "overhead.png");
  world::write_world_file(out.stage("world.yml").string(), spec);
  render::OverheadMap map(forest, spec.extent);
  core::write_image(out.stage("overhead.png").string(), map.image());

  const core::Pose T_world_body = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0);
  const core::PinholeCamera front(s.front_camera), down(s.down_camera);
  for (const auto& preset : render::illumination_names()) {
    auto ropts = s.render;
    ropts.illumination = preset;
    const render::Renderer renderer(ropts);
    const auto f = renderer.render(forest, front, T_world_body * front.T_body_camera());
    core::write_image(out.stage("front_" + preset + ".png").string(), f.bgr);
    if (preset == "summer") {
      core::write_image(out.stage("front_depth.png").string(),
                        core::colorize_depth(f.depth_m, ropts.max_range_m));
      core::write_image(out.stage("front_classes.png").string(),
                        render::colorize_classes(f.classes));
      const auto d = renderer.render(forest, down, T_world_body * down.T_body_camera());
      core::write_image(out.stage("down.png").string(), d.bgr);
    }
    say(c, "demo: rendered " + preset);
  }
  out.commit();
  say(c, "demo: wrote " + dir.string() + " (world.yml, overhead.png, front_*.png, down.png)");
}

}  // namespace thicket::app
