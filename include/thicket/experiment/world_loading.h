// How commands get their forest: a world file (--world) or a stem map (--stem-map).
#pragma once

#include <string>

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

// world::build_forest, its InputError ("the forest spans ...") naming `path`, the file the
// spec came from.
world::Forest build_forest_of(const world::WorldSpec& spec, const std::string& path);

// Heights as grown, so that a written world file says how tall each tree is.
void fill_heights(world::WorldSpec& spec, const world::Forest& forest);

}  // namespace thicket::experiment
