// A tree of the simulated forest: a trunk (vertical cylinder, optional lean), thin branches
// (some reaching flight height) and foliage (crown spheres, low leaves and bushes).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thicket/world/primitives.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::world {

// What a stem map or the generator says of a tree: where it stands and how big it is.
struct Stem {
  std::uint64_t id = 0;
  Vec2 xy_m = Vec2::Zero();  // base position on the ground
  double dbh_m = 0.3;        // diameter at breast height
  double height_m = 0;       // 0: from the allometry of TreeShapeOptions
};

// How a stem grows into branches and foliage.
struct TreeShapeOptions {
  double height_base_m = 4.0;         // allometry: height = base + scale * (1 - exp(-dbh / 0.25))
  double height_scale_m = 20.0;       // allometry scale
  double height_jitter = 0.15;        // relative random spread of the height
  double lean_max_deg = 4.0;          // trunks lean up to this far from vertical
  double crown_base_fraction = 0.55;  // the crown starts at this share of the height
  double crown_radius_per_m = 0.15;   // crown sphere radius per metre of tree height
  int crown_spheres = 3;              // spheres that make up the crown
  int branches_max = 6;               // branches per tree, uniform in [0, branches_max]
  double branch_low_share = 0.5;      // share of branches at flight height (0.8 to 3 m)
  double branch_length_m = 1.6;       // mean branch length
  double branch_radius_m = 0.025;     // branch radius
  double low_leaves_chance = 0.3;     // chance of a leaf cluster on the trunk at flight height
  double bush_chance = 0.15;          // chance of a bush beside the tree
  double bush_radius_m = 0.6;         // mean bush radius
};

void describe(core::ConfigSchema& schema, const std::string& prefix, TreeShapeOptions& opts);

struct Foliage {
  Sphere sphere;
  bool crown = false;  // part of the crown (bare in winter) rather than low leaves or a bush
};

struct Tree {
  Stem stem;
  Cylinder trunk;
  std::vector<Cylinder> branches;
  std::vector<Foliage> foliage;
};

// Grows the tree of `stem` standing at ground height `ground_z_m`; deterministic in
// (seed, stem.id).
Tree grow_tree(const Stem& stem, double ground_z_m, const TreeShapeOptions& opts,
               std::uint64_t seed);

}  // namespace thicket::world
