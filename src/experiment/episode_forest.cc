#include "thicket/experiment/episode_forest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/experiment/episode.h"
#include "thicket/experiment/world_loading.h"
#include "thicket/world/point_cloud.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

// A point cloud whose every point is higher than this is taken for elevations.
constexpr double kMaxLowestPointM = 10.0;

EpisodeForest make_forest(const Settings& s, const EpisodeSpec& e) {
  EpisodeForest f;
  const bool hil = e.scenario == Scenario::kUavHardwareInTheLoop;
  const std::string world_path = hil ? "" : e.world_path;
  std::string stem_map = hil ? e.virtual_obstacles_path : e.stem_map_path;
  if (hil && stem_map.empty()) {
    throw core::InputError("--scenario uav-hardware-in-the-loop needs --virtual-obstacles FILE");
  }
  if (hil && fs::path(stem_map).extension() == ".ply") {
    // A point cloud: every point a small obstacle (world/point_cloud.h).
    world::PointCloud cloud = world::read_ply_points(stem_map);
    // Heights above the ground, not elevations: a cloud whose lowest point is far above the
    // ground would fly free of every obstacle.
    double lowest_m = INFINITY;
    for (const world::Vec3& p : cloud.points) {
      if (p.allFinite()) lowest_m = std::min(lowest_m, p.z());
    }
    if (lowest_m > kMaxLowestPointM && std::isfinite(lowest_m)) {
      std::ostringstream os;
      os << "--virtual-obstacles " << stem_map << ": its lowest point is at z = " << lowest_m
         << " m; z is the height above the ground (at 0), not an elevation: subtract the "
            "ground's";
      throw core::InputError(os.str());
    }
    const world::Vec2 shift = shift_for_rendering(cloud.points, "point cloud " + stem_map);
    world::Forest points = forest_named(stem_map, [&] {
      return world::point_obstacle_forest(cloud.points, s.point_obstacles,
                                          world::Ground(s.ground, e.seed));
    });
    if (points.trees().empty()) {
      throw core::InputError("--virtual-obstacles " + stem_map +
                             ": no point above the ground (world.point_obstacles.min_z_m)");
    }
    std::ostringstream os;
    os << "virtual obstacles of point cloud " << stem_map << " (" << points.trees().size()
       << " points)" << moved_by(shift);
    f.description = os.str();
    f.source = std::make_unique<sim::FixedForestSource>(std::move(points),
                                                        world::points_extent(cloud.points));
    f.bounded = true;
    return f;
  }
  if (!world_path.empty() || !stem_map.empty()) {
    world::WorldSpec spec = load_world(world_path, stem_map, s, e.seed);
    const world::Vec2 shift = shift_for_rendering(spec);
    f.source = std::make_unique<sim::FixedForestSource>(
        build_forest_of(spec, world_path.empty() ? stem_map : world_path),
        world::stems_extent(spec.stems));
    f.bounded = true;
    f.description = (hil ? "virtual obstacles of " : "") + spec.source + moved_by(shift);
  } else {
    f.source = std::make_unique<sim::StreamingForestSource>(
        world::StreamingForest(s.streaming, s.generator, s.tree, s.ground, e.seed));
    std::ostringstream os;
    os << "generated, one tree per " << std::setprecision(3) << 1.0 / s.generator.density_per_m2
       << " m^2";
    f.description = os.str();
  }
  return f;
}

}  // namespace thicket::experiment
