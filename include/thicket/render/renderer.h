// Ray-cast rendering of the forest: colour (procedural bark, foliage and ground fixed in
// world coordinates; Lambert shading with ambient light; distance haze; sky with a sun),
// metric depth (z along the optical axis, +inf for sky) and a class mask.
// Speed comes from culling primitives into screen tiles by their exact projected bounds,
// nearest first, so that a pixel tests a handful of primitives (a tiled form of the
// bounding-volume culling of Rubin and Whitted, SIGGRAPH 1980), cut row by row to their
// outlines (tangent planes and cones), so that nearly every traced pixel sees one; the
// pixels no primitive covers are ground or sky, shaded in runs with SIMD.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "thicket/core/camera.h"
#include "thicket/render/appearance.h"
#include "thicket/render/camera_profile.h"
#include "thicket/render/ground_texture.h"
#include "thicket/render/illumination.h"
#include "thicket/world/forest.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::render {

struct RenderOptions {
  std::string illumination = "summer";  // preset: summer, winter, overcast, low-sun
  double max_range_m = 60.0;            // farther surfaces are sky (depth +inf)
  int tile_px = 16;                     // side of the screen tiles used for culling
  std::string ground_image;             // external ground texture image ("" = procedural)
  double ground_image_gsd_m = 0.1;      // metres per pixel of ground_image
  bool ground_image_modulation = true;  // ground_image times the slow brightness modulation
  double stereo_baseline_m = 0.12;      // distance between the stereo pair's centres
  int texture_seed = 7;                 // seed of the procedural textures
  AppearanceOptions appearance;         // each forest's own colours, textures and haze
  // What the sensors make of the rendered image (applied by the simulator's cameras and the
  // data sets, not by Renderer::render, which stays ideal).
  CameraProfileOptions camera;
};

void describe(core::ConfigSchema& schema, const std::string& prefix, RenderOptions& opts);

// Class mask values.
enum class PixelClass : std::uint8_t {
  kTrunk = 0,
  kBranch = 1,
  kFoliage = 2,
  kGround = 3,
  kSky = 4
};

struct Frame {
  cv::Mat bgr;      // CV_8UC3
  cv::Mat depth_m;  // CV_32FC1, z along the optical axis; +inf for sky
  cv::Mat classes;  // CV_8UC1, PixelClass values
};

struct StereoFrame {
  Frame left;
  Frame right;  // the left camera moved by baseline_m along its x axis (to the right)
  double baseline_m = 0;
};

// Colours for a class mask: trunk brown, branch orange, foliage green, ground grey, sky blue.
cv::Mat colorize_classes(const cv::Mat& classes);

class Renderer {
 public:
  explicit Renderer(const RenderOptions& opts);

  Frame render(const world::Forest& forest, const core::PinholeCamera& camera,
               const core::Pose& T_world_camera) const;
  StereoFrame render_stereo(const world::Forest& forest, const core::PinholeCamera& camera,
                            const core::Pose& T_world_left) const;

  const Illumination& illumination() const { return light_; }
  const RenderOptions& options() const { return opts_; }

 private:
  const RenderOptions opts_;
  const Illumination light_;
  // Shared by the renderers of equal ground options in this process (the front and downward
  // cameras of a flight, the forests of a data set): baking one costs a few hundred ms.
  const std::shared_ptr<const GroundTexture> ground_;
};

}  // namespace thicket::render
