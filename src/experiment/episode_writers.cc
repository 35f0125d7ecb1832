#include "thicket/experiment/episode_writers.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/world/world_file.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

namespace {

std::string csv_pose(const core::Pose& T) {
  const core::Vec3 p = T.translation();
  const core::Vec3 x = T.linear().col(0);
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << p.x() << "," << p.y() << "," << p.z() << ","
     << std::atan2(x.y(), x.x()) * 180.0 / core::kPi;
  return os.str();
}

}  // namespace

void write_summary(const fs::path& path, const EpisodeSummary& summary) {
  core::write_file(path, to_json(summary).dump(2) + "\n");
}

void write_trajectory(const fs::path& path, const sim::FlightResult& result) {
  std::ostringstream csv;
  csv << "t_s,x_m,y_m,z_m,yaw_deg,x_est_m,y_est_m,z_est_m,yaw_est_deg\n";
  for (const auto& p : result.trajectory) {
    csv << p.t_s << "," << csv_pose(p.T_world_body) << "," << csv_pose(p.T_world_body_estimate)
        << "\n";
  }
  core::write_file(path, csv.str());
}

void write_events(const fs::path& path, const sim::FlightResult& r) {
  std::ostringstream csv;
  csv << "t_s,event,detail,x_m,y_m,progress_m\n";
  std::size_t i = 0;
  auto intervention = [&](const sim::Intervention& iv) {
    csv << iv.t_s << ",intervention," << world::kind_name(iv.kind) << " of tree " << iv.stem_id
        << (iv.failure.empty() ? "" : " (" + iv.failure + ")") << "," << iv.p_world.x() << ","
        << iv.p_world.y() << "," << iv.progress_m << "\n";
  };
  for (const auto& rp : r.replans) {
    while (i < r.interventions.size() && r.interventions[i].t_s <= rp.t_s) {
      intervention(r.interventions[i++]);
    }
    csv << rp.t_s << ",replan," << planning::to_string(rp.status) << " best " << rp.best << " "
        << rp.points << " points " << std::setprecision(3) << rp.ms << " ms,,,\n";
  }
  for (; i < r.interventions.size(); ++i) intervention(r.interventions[i]);
  core::write_file(path, csv.str());
}

std::vector<std::string> write_episode(const fs::path& dir, const Settings& s, const EpisodeSpec& e,
                                       EpisodeForest& forest, const EpisodeFlight& flight,
                                       const EpisodeSummary& summary) {
  std::vector<std::string> files;
  auto stage = [&](const std::string& name) {
    files.push_back(name);
    return dir / name;
  };
  const sim::FlightResult& result = flight.result;
  write_summary(stage("summary.json"), summary);
  write_trajectory(stage("trajectory.csv"), result);
  write_events(stage("events.csv"), result);

  // Overhead: the forest under the whole path (rebuilt from the generator when unbounded).
  const world::Rect box = path_box(result, 8.0);
  std::optional<world::Forest> generated;  // a bounded source holds its forest already
  if (!forest.bounded) {
    world::WorldSpec view;
    view.seed = e.seed;
    view.ground = s.ground;
    view.tree_shape = s.tree;
    view.stems = world::ForestGenerator(s.generator, e.seed).stems_in(box);
    generated = world::build_forest(view);
  }
  const world::Forest& seen =
      generated ? *generated : forest.source->around(core::Vec2(box.min_x, box.min_y));
  core::write_image(stage("overhead.png").string(), draw_overhead(seen, box, result));
  if (flight.snapshot.taken) {
    const world::Forest& f =
        forest.source->around(flight.snapshot.T_world_body.translation().head<2>());
    core::write_image(stage("snapshot.png").string(), draw_snapshot(f, flight.snapshot));
  }
  if (!flight.examples.empty()) {
    core::write_image(stage("depth_examples.png").string(),
                      draw_depth_examples(flight.examples, s.depth.max_depth_m));
  }
  return files;
}

}  // namespace thicket::experiment
