// How commands get their forest: a world file (--world) or a stem map (--stem-map).
#pragma once

#include <string>
#include <vector>

#include "thicket/core/errors.h"
#include "thicket/experiment/settings.h"
#include "thicket/world/world_file.h"

namespace thicket::experiment {

// Exactly one of world_path and stem_map_path must be given; throws core::InputError
// otherwise or when the file is bad. A stem map takes ground and tree shapes from `s`, and
// its merging of multi-stem trees from s.stem_map; what it merged is printed to stderr as
// "thicket: warning: ...", once per process for each warning.
world::WorldSpec load_world(const std::string& world_path, const std::string& stem_map_path,
                            const Settings& s, std::uint64_t seed);

// world::shift_near_origin for flying or rendering a loaded spec, saying so on stderr (once
// per process and shift) when it moves the spec: the outputs' coordinates are then the
// map's plus the shift. Returns the shift.
world::Vec2 shift_for_rendering(world::WorldSpec& spec);
// The same for the points of a point cloud (their x and y), named `source` in the warning.
world::Vec2 shift_for_rendering(std::vector<world::Vec3>& points, const std::string& source);
// " (moved by X, Y m near the origin)" for a shift, "" for none: a forest's description.
std::string moved_by(const world::Vec2& shift);

// build(), its InputError ("the forest spans ...") naming `path`, the file the forest came
// from.
template <class Build>
world::Forest forest_named(const std::string& path, Build build) {
  try {
    return build();
  } catch (const core::InputError& e) {
    throw core::InputError(path + ": " + e.what());
  }
}

// world::build_forest of a spec loaded from `path`, its errors naming the file.
inline world::Forest build_forest_of(const world::WorldSpec& spec, const std::string& path) {
  return forest_named(path, [&] { return world::build_forest(spec); });
}

// Heights as grown, so that a written world file says how tall each tree is.
void fill_heights(world::WorldSpec& spec, const world::Forest& forest);

}  // namespace thicket::experiment
