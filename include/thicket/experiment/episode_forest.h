// The forest an episode flies through: a generated (streaming) forest, a world file, a stem
// map, or in the hardware-in-the-loop scenario the virtual obstacles the planner is fed and
// collisions are counted against (a stem map or a PLY point cloud, world/point_cloud.h).
#pragma once

#include <memory>
#include <string>

#include "thicket/experiment/settings.h"
#include "thicket/sim/flight_loop.h"

namespace thicket::experiment {

struct EpisodeSpec;

struct EpisodeForest {
  std::unique_ptr<sim::ForestSource> source;
  bool bounded = false;     // a fixed forest (else generated around the vehicle)
  std::string description;  // for summary.json's `forest`
};

// The forest of a resolved spec; core::InputError for a bad or missing file.
EpisodeForest make_forest(const Settings& s, const EpisodeSpec& e);

}  // namespace thicket::experiment
