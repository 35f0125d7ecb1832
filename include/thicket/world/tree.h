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
  // Species: each forest's share of conifers is uniform in [conifer_share_min, max], drawn
  // from its seed; a conifer's crown is a cone of spheres from low on the trunk to its top,
  // evergreen (kept in winter).
  double conifer_share_min = 0.0;
  double conifer_share_max = 0.0;
  // Undergrowth (world/undergrowth.h): saplings and bushes up to the flight band.
  double undergrowth_per_m2 = 0.0;         // saplings and bushes per m^2 (0: none)
  double undergrowth_sapling_share = 0.5;  // share of saplings (a thin stem, a leafy top)
  double undergrowth_min_height_m = 1.0;   // tops uniform in [min, max]
  double undergrowth_max_height_m = 2.5;
};

void describe(core::ConfigSchema& schema, const std::string& prefix, TreeShapeOptions& opts);

struct Foliage {
  Sphere sphere;
  bool crown = false;  // part of the crown (bare in winter) rather than low leaves or a bush
};

struct Tree {
  Stem stem;
  bool undergrowth = false;  // a sapling or bush (world/undergrowth.h): its stem is a branch
  Cylinder trunk;
  std::vector<Cylinder> branches;
  std::vector<Foliage> foliage;
};

// Grows the tree of `stem` standing at ground height `ground_z_m`; deterministic in
// (seed, stem.id). Broadleaf trees are those of earlier versions, whatever the conifer share.
Tree grow_tree(const Stem& stem, double ground_z_m, const TreeShapeOptions& opts,
               std::uint64_t seed);

// The share of conifers of the forest of `seed`.
double conifer_share(const TreeShapeOptions& opts, std::uint64_t seed);

}  // namespace thicket::world
