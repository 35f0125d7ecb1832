// thicket fly: the closed loop through a generated forest, a world file or a stem map.
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/render/overhead.h"
#include "thicket/sim/flight_loop.h"
#include "world_loading.h"

namespace thicket::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A picture of one replan: the forest around the vehicle, the memory's points, the fan coloured
// by collision score and the chosen trajectory.
struct Snapshot {
  bool taken = false;
  core::Pose T_world_body = core::Pose::Identity();
  std::vector<std::vector<core::Vec3>> fan;  // world frame
  std::vector<bool> in_collision;
  int best = -1;
  std::vector<core::Vec3> points;
};

cv::Mat draw_snapshot(const world::Forest& forest, const Snapshot& s) {
  const core::Vec3 p = s.T_world_body.translation();
  const world::Rect area{p.x() - 4, p.y() - 8, p.x() + 12, p.y() + 8};
  render::OverheadOptions oo;
  oo.px_per_m = 50;
  oo.show_crowns = false;
  render::OverheadMap map(forest, area, oo);
  cv::Mat& img = map.image();
  for (const auto& q : s.points) cv::circle(img, map.to_px(q.head<2>()), 2, {40, 40, 230}, -1);
  for (std::size_t i = 0; i < s.fan.size(); ++i) {
    const bool best = static_cast<int>(i) == s.best;
    const cv::Scalar colour = best                ? cv::Scalar(30, 200, 30)
                              : s.in_collision[i] ? cv::Scalar(60, 60, 200)
                                                  : cv::Scalar(200, 160, 60);
    for (std::size_t j = 1; j < s.fan[i].size(); ++j) {
      cv::line(img, map.to_px(s.fan[i][j - 1].head<2>()), map.to_px(s.fan[i][j].head<2>()), colour,
               best ? 3 : 1, cv::LINE_AA);
    }
  }
  cv::circle(img, map.to_px(p.head<2>()), 6, {0, 0, 0}, 2, cv::LINE_AA);
  return img;
}

std::string csv_pose(const core::Pose& T) {
  const core::Vec3 p = T.translation();
  const core::Vec3 x = T.linear().col(0);
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << p.x() << "," << p.y() << "," << p.z() << ","
     << std::atan2(x.y(), x.x()) * 180.0 / core::kPi;
  return os.str();
}

}  // namespace

void cmd_fly(const Settings& s, const Common& c, const FlyArgs& a) {
  if (a.perception != "known-obstacles") {
    throw core::InputError("--perception " + a.perception + ": expected known-obstacles");
  }
  // 0 means "not given": the configuration's value.
  if (a.speed_m_s != 0 && !(a.speed_m_s > 0 && a.speed_m_s <= 10)) {
    throw core::InputError("--speed " + std::to_string(a.speed_m_s) + ": must be in (0, 10] m/s");
  }
  if (a.distance_m != 0 && !(a.distance_m > 0)) {
    throw core::InputError("--distance " + std::to_string(a.distance_m) + ": must be > 0 m");
  }
  if (a.density_per_m2 != 0 && !(a.density_per_m2 > 0 && a.density_per_m2 <= 0.5)) {
    throw core::InputError("--density " + std::to_string(a.density_per_m2) +
                           ": must be in (0, 0.5] trees per m^2");
  }
  auto flight = s.flight;
  if (a.speed_m_s > 0) flight.speed_m_s = a.speed_m_s;
  if (a.distance_m > 0) flight.distance_m = a.distance_m;
  auto gen = s.generator;
  if (a.density_per_m2 > 0) gen.density_per_m2 = a.density_per_m2;

  std::unique_ptr<sim::ForestSource> forest;
  world::WorldSpec spec;
  const bool bounded = !a.world.world_path.empty() || !a.world.stem_map_path.empty();
  if (bounded) {
    spec = load_world(a.world.world_path, a.world.stem_map_path, s, c.seed);
    forest = std::make_unique<sim::FixedForestSource>(world::build_forest(spec),
                                                      world::stems_extent(spec.stems));
  } else {
    forest = std::make_unique<sim::StreamingForestSource>(
        world::StreamingForest(s.streaming, gen, s.tree, s.ground, c.seed));
  }
  const core::PinholeCamera camera(s.front_camera);
  sim::KnownObstacles eyes(camera, s.known_obstacles);
  const auto library = planning::TrajectoryLibrary::build(s.library);
  sim::FlightStackOptions stack{s.planner, s.memory, s.pursuit, s.quadrotor, s.encounters};

  core::StagedOutput out(c.out.empty() ? fs::path("flight") : fs::path(c.out));
  Snapshot snap;
  double next_report_m = 100;
  say(c, "flying " + std::to_string(static_cast<int>(flight.distance_m)) + " m at " +
             std::to_string(flight.speed_m_s).substr(0, 4) + " m/s, " + a.perception + ", " +
             (bounded ? spec.source : "generated forest"));
  const auto result =
      sim::fly(*forest, eyes, library, flight, stack, c.seed, [&](const sim::ReplanView& v) {
        if (!snap.taken && v.distance_m >= std::min(50.0, 0.25 * flight.distance_m) &&
            v.plan.best >= 0 && !v.memories[0].empty()) {
          snap.taken = true;
          snap.T_world_body = v.T_world_body;
          snap.best = v.plan.best;
          for (std::size_t i = 0; i < library.size(); ++i) {
            std::vector<core::Vec3> w;
            for (const auto& q : library[i].resample(0.25)) w.push_back(v.plan.T_local_start * q);
            snap.fan.push_back(w);
            snap.in_collision.push_back(v.plan.scores[i].in_collision);
          }
          for (const auto& m : v.memories[0].points()) snap.points.push_back(m.p_local);
        }
        if (v.distance_m >= next_report_m) {
          say(c, "  " + std::to_string(static_cast<int>(v.distance_m)) + " m");
          next_report_m += 100;
        }
      });

  const auto& e = result.encounters;
  json j;
  j["perception"] = a.perception;
  j["forest"] = bounded ? spec.source : "generated, density " + std::to_string(gen.density_per_m2);
  j["speed_m_s"] = flight.speed_m_s;
  j["seed"] = c.seed;
  j["distance_m"] = result.distance_m;
  j["time_s"] = result.time_s;
  j["timed_out"] = result.timed_out;
  j["crossings"] = result.crossings;
  j["interventions"] = result.interventions.size();
  j["mean_distance_between_interventions_m"] = result.mean_distance_between_interventions_m();
  j["trees_encountered"] = e.encountered;
  j["trees_avoided_pct"] = e.avoided_pct();
  j["large_trees_avoided_pct"] = e.large_avoided_pct();
  j["small_trees_avoided_pct"] = e.small_avoided_pct();
  j["large_trees_encountered"] = e.large_encountered;
  j["small_trees_encountered"] = e.small_encountered;
  j["replan_ms_p50"] = result.replan_ms_quantile(0.5);
  j["replan_ms_p99"] = result.replan_ms_quantile(0.99);
  j["realtime_factor"] = result.wall_s > 0 ? result.time_s / result.wall_s : 0.0;
  std::ofstream(out.stage("summary.json")) << j.dump(2) << "\n";

  {
    std::ofstream csv(out.stage("trajectory.csv"));
    csv << "t_s,x_m,y_m,z_m,yaw_deg\n";
    for (const auto& p : result.trajectory) csv << p.t_s << "," << csv_pose(p.T_world_body) << "\n";
  }
  {
    std::ofstream csv(out.stage("events.csv"));
    csv << "t_s,event,detail,x_m,y_m,distance_m\n";
    std::size_t i = 0;
    for (const auto& r : result.replans) {
      while (i < result.interventions.size() && result.interventions[i].t_s <= r.t_s) {
        const auto& iv = result.interventions[i++];
        csv << iv.t_s << ",intervention," << world::kind_name(iv.kind) << " of tree " << iv.stem_id
            << "," << iv.p_world.x() << "," << iv.p_world.y() << "," << iv.distance_m << "\n";
      }
      csv << r.t_s << ",replan," << planning::to_string(r.status) << " best " << r.best << " "
          << r.points << " points " << std::setprecision(3) << r.ms << " ms,,,\n";
    }
    for (; i < result.interventions.size(); ++i) {
      const auto& iv = result.interventions[i];
      csv << iv.t_s << ",intervention," << world::kind_name(iv.kind) << " of tree " << iv.stem_id
          << "," << iv.p_world.x() << "," << iv.p_world.y() << "," << iv.distance_m << "\n";
    }
  }

  // Overhead: the forest under the whole path (rebuilt from the generator when unbounded).
  world::Rect box{1e18, 1e18, -1e18, -1e18};
  for (const auto& p : result.trajectory) {
    const core::Vec3 q = p.T_world_body.translation();
    box = {std::min(box.min_x, q.x()), std::min(box.min_y, q.y()), std::max(box.max_x, q.x()),
           std::max(box.max_y, q.y())};
  }
  box = {box.min_x - 8, box.min_y - 8, box.max_x + 8, box.max_y + 8};
  world::WorldSpec view = spec;
  if (!bounded) {
    view.seed = c.seed;
    view.ground = s.ground;
    view.tree_shape = s.tree;
    view.stems = world::ForestGenerator(gen, c.seed).stems_in(box);
  }
  const world::Forest view_forest = world::build_forest(view);
  render::OverheadOptions oo;
  oo.max_side_px = 4000;
  oo.show_crowns = false;
  render::OverheadMap map(view_forest, box, oo);
  cv::Mat& img = map.image();
  for (std::size_t k = 1; k < result.trajectory.size(); ++k) {
    const core::Vec3 a0 = result.trajectory[k - 1].T_world_body.translation();
    const core::Vec3 a1 = result.trajectory[k].T_world_body.translation();
    if ((a1 - a0).head<2>().norm() > 2.0) continue;  // a reset or a new crossing
    cv::line(img, map.to_px(a0.head<2>()), map.to_px(a1.head<2>()), {200, 60, 20}, 2, cv::LINE_AA);
  }
  for (const auto& iv : result.interventions) {
    cv::drawMarker(img, map.to_px(iv.p_world.head<2>()), {0, 0, 230}, cv::MARKER_TILTED_CROSS, 14,
                   3);
  }
  core::write_image(out.stage("overhead.png").string(), img);
  if (snap.taken) {
    const world::Forest& f = forest->around(snap.T_world_body.translation().head<2>());
    core::write_image(out.stage("snapshot.png").string(), draw_snapshot(f, snap));
  }
  out.commit();
  std::ostringstream line;
  line << std::fixed << std::setprecision(1) << result.distance_m << " m, "
       << result.interventions.size() << " interventions, " << e.encountered
       << " trees encountered, " << std::setprecision(2) << e.avoided_pct() << " % avoided ("
       << e.large_avoided_pct() << " % large, " << e.small_avoided_pct() << " % small); replan p50 "
       << std::setprecision(3) << result.replan_ms_quantile(0.5) << " ms, realtime x"
       << std::setprecision(1) << j["realtime_factor"].get<double>();
  say(c, line.str());
  say(c, "wrote " + out.dir().string() + "/{summary.json,trajectory.csv,events.csv,overhead.png" +
             (snap.taken ? ",snapshot.png}" : "}"));
}

}  // namespace thicket::app
