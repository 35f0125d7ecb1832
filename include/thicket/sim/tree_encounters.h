// Trees encountered and avoided on a flight, the measure of Dey, Shankar, Zeng et al. (sec.
// "Experiments": "trees avoided" and "distance between interventions"). A tree is encountered
// when the vehicle's centre passes within encounter_distance_m of its trunk's surface, or hits
// any part of it; it is avoided when it was encountered and never hit. Large trees have a
// diameter at breast height of at least large_dbh_m.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>

#include "thicket/core/geometry.h"
#include "thicket/world/forest.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct EncounterOptions {
  double encounter_distance_m = 2.0;  // passing this near a trunk's surface encounters it
  double large_dbh_m = 0.25;          // trees at least this thick count as large
};

void describe(core::ConfigSchema& schema, const std::string& prefix, EncounterOptions& opts);

struct EncounterCounts {
  int encountered = 0, avoided = 0;
  int large_encountered = 0, large_avoided = 0;
  int small_encountered = 0, small_avoided = 0;
  // Percentages (100 when nothing was encountered: nothing was failed).
  double avoided_pct() const { return pct(avoided, encountered); }
  double large_avoided_pct() const { return pct(large_avoided, large_encountered); }
  double small_avoided_pct() const { return pct(small_avoided, small_encountered); }

 private:
  static double pct(int a, int n) { return n > 0 ? 100.0 * a / n : 100.0; }
};

class TreeEncounters {
 public:
  explicit TreeEncounters(const EncounterOptions& opts = {}) : opts_(opts) {}

  // The vehicle's centre is at p_world in `forest` (trees are keyed by stem id, so a
  // streaming forest's rebuilt windows count a tree once).
  void observe(const world::Forest& forest, const core::Vec3& p_world);
  // The vehicle hit the tree of stem `stem_id` in `forest` (any part of it; a contact's
  // obstacle_id). An id the forest does not hold is counted with diameter 0 (small).
  void hit(const world::Forest& forest, std::uint64_t stem_id);

  EncounterCounts counts() const;
  bool was_hit(std::uint64_t stem_id) const;

 private:
  struct Record {
    double dbh_m = 0;
    bool hit = false;
  };
  const EncounterOptions opts_;
  std::unordered_map<std::uint64_t, Record> trees_;
};

}  // namespace thicket::sim
