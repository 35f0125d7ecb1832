#include "thicket/experiment/world_loading.h"

#include <iomanip>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/world/point_cloud.h"
#include "thicket/world/stem_map.h"

namespace thicket::experiment {
namespace {

// Each warning once per process: an experiment loads one stem map for every episode.
void warn_once(const std::vector<std::string>& warnings) {
  static std::mutex mutex;
  static std::set<std::string> said;
  const std::lock_guard lock(mutex);
  for (const auto& w : warnings) {
    if (said.insert(w).second) std::cerr << "thicket: warning: " << w << "\n";
  }
}

}  // namespace

world::WorldSpec load_world(const std::string& world_path, const std::string& stem_map_path,
                            const Settings& s, std::uint64_t seed) {
  if (world_path.empty() == stem_map_path.empty()) {
    throw core::InputError("give exactly one of --world FILE.yml and --stem-map FILE.csv");
  }
  if (!world_path.empty()) return world::read_world_file(world_path);
  world::WorldSpec spec;
  spec.seed = seed;
  spec.source = "stem map " + stem_map_path;
  spec.ground = s.ground;
  spec.tree_shape = s.tree;
  world::StemMap map = world::read_stem_map(stem_map_path, s.stem_map);
  warn_once(map.warnings);
  spec.stems = std::move(map.stems);
  spec.extent = world::stems_extent(spec.stems);
  return spec;
}

namespace {

void warn_moved(const std::string& source, const world::Vec2& d) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(0) << source << ": coordinates beyond "
     << world::kNearOriginM << " m, moved by (" << d.x() << ", " << d.y()
     << ") m near the origin; positions in the outputs are the map's plus this";
  warn_once({os.str()});
}

}  // namespace

world::Vec2 shift_for_rendering(world::WorldSpec& spec) {
  const world::Vec2 d = world::shift_near_origin(spec);
  if (!d.isZero()) warn_moved(spec.source, d);
  return d;
}

world::Vec2 shift_for_rendering(std::vector<world::Vec3>& points, const std::string& source) {
  const world::Vec2 d = world::near_origin_shift(world::points_extent(points));
  if (d.isZero()) return d;
  for (world::Vec3& p : points) p.head<2>() += d;
  warn_moved(source, d);
  return d;
}

std::string moved_by(const world::Vec2& shift) {
  if (shift.isZero()) return "";
  std::ostringstream os;
  os << std::fixed << std::setprecision(0) << " (moved by " << shift.x() << ", " << shift.y()
     << " m near the origin)";
  return os.str();
}

void fill_heights(world::WorldSpec& spec, const world::Forest& forest) {
  for (std::size_t i = 0; i < spec.stems.size(); ++i) {
    spec.stems[i].height_m = forest.trees()[i].stem.height_m;
  }
}

}  // namespace thicket::experiment
