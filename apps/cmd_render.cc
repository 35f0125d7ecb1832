#include <array>
#include <cmath>
#include <sstream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/experiment/world_loading.h"

namespace thicket::app {
namespace fs = std::filesystem;

core::Pose parse_pose(const std::string& text) {
  std::vector<double> v;
  bool ok = true;
  std::stringstream ss(text);
  for (std::string f; ok && std::getline(ss, f, ',');) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(f, &used));
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && used == f.size();
  }
  if (!ok || text.empty() || text.back() == ',') v.clear();
  if (v.size() != 6) {
    throw core::InputError("--pose " + text +
                           ": expected x,y,z,yaw_deg,pitch_deg,roll_deg (6 numbers)");
  }
  for (int i = 0; i < 6; ++i) {
    const double bound = i < 3 ? 1e7 : (i == 4 ? 90 : 360);
    if (!(std::abs(v[i]) <= bound)) {
      throw core::InputError(
          "--pose " + text + ": " +
          std::array<const char*, 6>{"x", "y", "z", "yaw_deg", "pitch_deg", "roll_deg"}[i] +
          " must be finite, within +-" + fmt(bound, 0));
    }
  }
  return core::pose_from_xyz_ypr({v[0], v[1], v[2]}, core::deg_to_rad(v[3]), core::deg_to_rad(v[4]),
                                 core::deg_to_rad(v[5]));
}

namespace {

// rgb.png is what the camera delivers (render.camera, at rest), the rest the renderer's truth.
void stage_frame(const core::StagedFolder& out, const render::Frame& f, const std::string& prefix,
                 double max_depth_m, const render::CameraProfile& profile,
                 const core::PinholeCamera& cam, std::uint64_t seed) {
  core::write_image(out.stage(prefix + "rgb.png").string(),
                    profile.apply(f.bgr, f.depth_m, cam, {}, seed));
  core::write_pfm(out.stage(prefix + "depth.pfm").string(), f.depth_m);
  core::write_image(out.stage(prefix + "depth.png").string(),
                    core::colorize_depth(f.depth_m, max_depth_m));
  core::write_image(out.stage(prefix + "classes.png").string(),
                    render::colorize_classes(f.classes));
}

}  // namespace

void cmd_render(const Settings& s, const Common& c, const WorldArgs& w, const std::string& camera,
                const std::string& pose, bool stereo) {
  if (camera != "front" && camera != "down") {
    throw core::InputError("--camera " + camera + ": expected front or down");
  }
  core::Pose T_world_body = parse_pose(pose);  // in the map's coordinates
  refuse_output_over_inputs(c.out.empty() ? "render" : c.out,
                            {{"--world", w.world_path}, {"--stem-map", w.stem_map_path}});
  const auto& ropts = s.render;  // --illumination is render.illumination
  auto spec = experiment::load_world(w.world_path, w.stem_map_path, s, c.seed);
  const world::Vec2 shift = experiment::shift_for_rendering(spec);
  T_world_body.translation() += core::Vec3(shift.x(), shift.y(), 0.0);
  const world::Forest forest =
      experiment::build_forest_of(spec, w.world_path.empty() ? w.stem_map_path : w.world_path);
  const core::PinholeCamera cam(camera == "front" ? s.front_camera : s.down_camera);
  const render::Renderer renderer(ropts);
  // The downward camera's frames are not streamed, so not compressed (as in the flights).
  const render::CameraProfile profile(camera == "down" ? render::uncompressed(ropts.camera)
                                                       : ropts.camera);
  const core::Pose T_world_camera = T_world_body * cam.T_body_camera();
  // A folder of its own: an earlier render's files (right_* of a stereo one) do not stay.
  core::StagedFolder out(c.out.empty() ? fs::path("render") : fs::path(c.out), "rgb.png");
  if (stereo) {
    const auto pair = renderer.render_stereo(forest, cam, T_world_camera);
    stage_frame(out, pair.left, "", ropts.max_range_m, profile, cam, c.seed);
    stage_frame(out, pair.right, "right_", ropts.max_range_m, profile, cam, c.seed ^ 0x5157);
  } else {
    stage_frame(out, renderer.render(forest, cam, T_world_camera), "", ropts.max_range_m, profile,
                cam, c.seed);
  }
  out.commit();
  say(c, "wrote " + out.target().string() + "/{rgb.png,depth.pfm,depth.png,classes.png}" +
             (stereo ? " and right_*" : ""));
}

}  // namespace thicket::app
