#include "thicket/sim/tree_encounters.h"

#include <algorithm>

#include "thicket/core/config.h"

namespace thicket::sim {

void describe(core::ConfigSchema& s, const std::string& p, EncounterOptions& o) {
  s.add(p + ".encounter_distance_m", &o.encounter_distance_m, "m",
        "passing this near a trunk's surface encounters the tree")
      .min(0, true);
  s.add(p + ".large_dbh_m", &o.large_dbh_m, "m", "trees at least this thick count as large").min(0);
}

void TreeEncounters::observe(const world::Forest& forest, const core::Vec3& p_world) {
  const auto& prims = forest.primitives();
  for (const std::uint32_t i :
       forest.primitives_near(p_world.head<2>(), opts_.encounter_distance_m + 1.0)) {
    const world::Primitive& prim = prims[i];
    if (prim.kind != world::ObstacleKind::kTrunk) continue;
    // Distance to the trunk's axis in the ground plane, less its radius: the vehicle passing
    // over a short trunk's top still passes it.
    const auto& c = prim.cylinder;
    const core::Vec3 axis = c.b - c.a;
    const double length = axis.norm();
    const core::Vec3 d = length > 0 ? core::Vec3(axis / length) : core::Vec3::UnitZ();
    const double along = std::clamp((p_world - c.a).dot(d), 0.0, length);
    const core::Vec3 foot = c.a + along * d;
    const double surface_m = (p_world - foot).head<2>().norm() - c.radius_m;
    if (surface_m > opts_.encounter_distance_m) continue;
    const auto& stem = forest.trees()[prim.tree].stem;
    trees_.try_emplace(stem.id, Record{stem.dbh_m, false});
  }
}

void TreeEncounters::hit(const world::Forest& forest, std::uint64_t stem_id) {
  double dbh_m = 0;
  for (const auto& t : forest.trees()) {
    if (t.stem.id != stem_id) continue;
    if (t.undergrowth) return;  // a sapling or bush: an obstacle, not a tree
    dbh_m = t.stem.dbh_m;
  }
  trees_[stem_id] = Record{dbh_m, true};
}

bool TreeEncounters::was_hit(std::uint64_t stem_id) const {
  const auto it = trees_.find(stem_id);
  return it != trees_.end() && it->second.hit;
}

EncounterCounts TreeEncounters::counts() const {
  EncounterCounts c;
  for (const auto& [id, r] : trees_) {
    const bool large = r.dbh_m >= opts_.large_dbh_m;
    ++c.encountered;
    (large ? c.large_encountered : c.small_encountered)++;
    if (!r.hit) {
      ++c.avoided;
      (large ? c.large_avoided : c.small_avoided)++;
    }
  }
  return c;
}

}  // namespace thicket::sim
