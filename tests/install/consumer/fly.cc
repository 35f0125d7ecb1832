// Flies 20 m through a generated forest with the installed library: the stack on rendered
// ground-truth depth and the true pose. Exit 0 when it arrives; prints the summary.
#include <cstdio>
#include <filesystem>

#include "thicket/core/camera.h"
#include "thicket/sim/depth_perception.h"
#include "thicket/sim/flight_loop.h"
#include "thicket/sim/sensor_rig.h"
#include "thicket/stack/flight_stack.h"
#include "thicket/world/generator.h"
#include "thicket/world/world_file.h"

int main() {
  using namespace thicket;
  if (!std::filesystem::exists(std::filesystem::path(THICKET_CONFIG_DIR) / "stack.yml")) {
    std::printf("the package's default configuration is missing in %s\n", THICKET_CONFIG_DIR);
    return 1;
  }
  world::WorldSpec spec;
  spec.seed = 3;
  spec.extent = {0, -15, 40, 15};
  spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, 3).stems_in(spec.extent);
  sim::FixedForestSource forest(world::build_forest(spec), spec.extent);
  const core::PinholeCamera front(core::default_front_camera());
  const core::PinholeCamera down(core::default_down_camera());
  sim::RenderedDepth eyes(sim::DepthSource::kGroundTruth, {}, front, {});
  stack::FlightStackOptions so;
  so.perception = stack::PerceptionMode::kDepthImage;
  so.pose = stack::PoseSource::kExternal;
  const auto library = planning::TrajectoryLibrary::build({});
  stack::FlightStack stack(so, library, down);
  sim::SensorRig rig({}, {}, down, {}, {}, false, 4);
  sim::FlightOptions o;
  o.distance_m = 20;
  const sim::FlightResult r = sim::fly(forest, eyes, rig, stack, o, {}, {}, 5);
  std::printf("progress %.1f m in %.1f s, %d trees encountered, %d interventions\n",
              r.progress_m, r.time_s, r.encounters.encountered,
              static_cast<int>(r.interventions.size()));
  return r.progress_m >= 20.0 ? 0 : 1;
}
