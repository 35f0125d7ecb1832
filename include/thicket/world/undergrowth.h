// Undergrowth in the flight band (issue 14, part 2): saplings (a thin stem with a leafy top)
// and bushes up to TreeShapeOptions::undergrowth_max_height_m, scattered by a homogeneous
// Poisson process per square tile of a seeded hash, as the generator places stems
// (world/generator.h), and kept clear of the trunks. Like branches and foliage they grow
// again from the forest's seed, so world files store only the options. Their woody parts are
// branches (ObstacleKind::kBranch), not trunks: they are obstacles, never counted as trees.
#pragma once

#include <cstdint>
#include <vector>

#include "thicket/world/generator.h"
#include "thicket/world/ground.h"
#include "thicket/world/tree.h"

namespace thicket::world {

// Side of the undergrowth's tiles: a plant is the same whichever area asks for it.
inline constexpr double kUndergrowthTileM = 8.0;
// No plant stands closer than this to a trunk's surface.
inline constexpr double kUndergrowthClearanceM = 0.3;

// The undergrowth whose bases lie in `area`, standing on `ground`, clear of `stems` (those
// outside `area` are not seen: plants at its very edge may differ from a larger area's).
// Each is a Tree with `undergrowth` set, id with the top bit set; deterministic in
// (seed, tile).
std::vector<Tree> grow_undergrowth(const Rect& area, const std::vector<Stem>& stems,
                                   const Ground& ground, const TreeShapeOptions& opts,
                                   std::uint64_t seed);

}  // namespace thicket::world
