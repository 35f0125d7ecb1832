// World files: a YAML description of one forest (its stems, ground and tree shapes) that
// `thicket world generate` and `thicket world import` write and every command reads. Branches
// and foliage are not stored: they grow again from (seed, stem id), identically.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thicket/world/forest.h"
#include "thicket/world/generator.h"

namespace thicket::world {

struct WorldSpec {
  std::uint64_t seed = 0;  // grows branches and foliage, undulates the ground
  std::string source;      // where the stems came from, for people
  Rect extent;             // area the stems cover
  GroundOptions ground;
  TreeShapeOptions tree_shape;
  std::vector<Stem> stems;
};

// The forest of a spec: each stem grown into a tree standing on the ground.
Forest build_forest(const WorldSpec& spec);

// Writes `spec` to `path` (YAML). The caller stages `path` for atomicity.
void write_world_file(const std::string& path, const WorldSpec& spec);
// Reads a world file strictly; throws core::InputError naming the file, line and key.
WorldSpec read_world_file(const std::string& path);

// Extent of a set of stems (their bases), or an empty rectangle.
Rect stems_extent(const std::vector<Stem>& stems);

// Beyond this distance from the origin (UTM eastings and northings, say), coordinates lose
// the precision of the renderer's float arithmetic: at a northing of 3.4e6 m a float steps by
// 0.25 m, and the ground under the downward camera turns to blocks.
constexpr double kNearOriginM = 1e4;

// The shift that moves an extent reaching beyond kNearOriginM on an axis by a whole number of
// kilometres along it, so that it starts in [0, 1000) m there; zero on an axis that stays.
Vec2 near_origin_shift(const Rect& extent);
// Moves a spec by near_origin_shift(spec.extent) (added to every coordinate) and returns the
// shift. The stems keep their ids, sizes and order.
Vec2 shift_near_origin(WorldSpec& spec);

}  // namespace thicket::world
