#include "thicket/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <list>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "flat_ground.h"
#include "row_mask.h"
#include "shading.h"
#include "surface_noise.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "tile_culling.h"
#include "undulating_ground.h"

namespace thicket::render {

using core::Mat3;

void describe(core::ConfigSchema& s, const std::string& p, RenderOptions& o) {
  s.add(p + ".illumination", &o.illumination, "", "illumination preset")
      .one_of(illumination_names());
  s.add(p + ".max_range_m", &o.max_range_m, "m", "farther surfaces render as sky").min(1);
  s.add(p + ".tile_px", &o.tile_px, "px", "side of the screen tiles used for culling")
      .min(4)
      .max(128);
  s.add(p + ".ground_image", &o.ground_image, "",
        "external ground texture image (\"\": procedural)");
  s.add(p + ".ground_image_gsd_m", &o.ground_image_gsd_m, "m/px",
        "ground sample distance of ground_image")
      .min(0.001, false)
      .max(100);
  s.add(p + ".ground_image_modulation", &o.ground_image_modulation, "",
        "ground_image times the procedural ground's slow brightness modulation (74.6 m period), "
        "which hides the tile's repetition (false: the image's own pixels)");
  s.add(p + ".stereo_baseline_m", &o.stereo_baseline_m, "m", "baseline of the stereo pair")
      .min(0.01)
      .max(2);
  s.add(p + ".texture_seed", &o.texture_seed, "", "seed of the procedural textures").min(0);
  describe(s, p + ".appearance", o.appearance);
  describe(s, p + ".camera", o.camera);
}

cv::Mat colorize_classes(const cv::Mat& classes) {
  static const cv::Vec3b palette[] = {
      {40, 70, 120}, {30, 140, 230}, {40, 170, 40}, {140, 140, 140}, {235, 200, 130}};
  cv::Mat out(classes.size(), CV_8UC3);
  for (int r = 0; r < classes.rows; ++r) {
    for (int c = 0; c < classes.cols; ++c) {
      out.at<cv::Vec3b>(r, c) = palette[std::min<int>(classes.at<uchar>(r, c), 4)];
    }
  }
  return out;
}

namespace {

// The ground texture of `o` and `light`, built once per process for each key and kept for
// the last kCachedGrounds keys (a texture is about 6 MB).
std::shared_ptr<const GroundTexture> make_ground(const RenderOptions& o,
                                                 const Illumination& light) {
  constexpr std::size_t kCachedGrounds = 8;
  const auto seed = static_cast<std::uint32_t>(o.texture_seed);
  std::ostringstream key;
  key.precision(17);
  if (!o.ground_image.empty()) {
    key << "image " << o.ground_image << ' ' << o.ground_image_gsd_m << ' ' << seed << ' '
        << o.ground_image_modulation;
  } else {
    key << "procedural " << light.ground_a_rgb.transpose() << ' ' << light.ground_b_rgb.transpose()
        << ' ' << seed;
  }
  static std::mutex mu;
  static std::list<std::pair<std::string, std::shared_ptr<const GroundTexture>>> cache;
  std::lock_guard<std::mutex> lock(mu);  // one texture is baked at a time
  for (auto it = cache.begin(); it != cache.end(); ++it) {
    if (it->first == key.str()) {
      cache.splice(cache.begin(), cache, it);  // most recently used first
      return cache.front().second;
    }
  }
  auto made = std::make_shared<const GroundTexture>(
      o.ground_image.empty() ? GroundTexture::procedural(light, seed)
                             : GroundTexture::from_image(o.ground_image, o.ground_image_gsd_m, seed,
                                                         o.ground_image_modulation));
  cache.emplace_front(key.str(), made);
  if (cache.size() > kCachedGrounds) cache.pop_back();
  return made;
}

}  // namespace

Renderer::Renderer(const RenderOptions& opts)
    : opts_(core::validated(opts, "render")),
      light_(illumination_preset(opts.illumination)),
      ground_(make_ground(opts, light_)) {}

namespace {

// A candidate of one tile as one row of pixels sees it: the pixels [lo, hi] it may cover.
struct Span {
  std::uint32_t slot;
  float lower_bound_m;
  int lo, hi;
};

}  // namespace

Frame Renderer::render(const world::Forest& forest, const core::PinholeCamera& camera,
                       const core::Pose& T_world_camera) const {
  const auto& K = camera.intrinsics();
  const int W = K.width_px, H = K.height_px;
  const core::Mat3 R = T_world_camera.linear();
  const Vec3 o = T_world_camera.translation();
  const double range = opts_.max_range_m;
  const world::Ground& ground = forest.ground();
  // This forest's own palette, texture scales and haze (the preset's unless appearance.vary).
  const ForestAppearance look = draw_appearance(opts_.appearance, ground.seed());
  const Illumination light = with_appearance(light_, look);
  const Illumination ground_lit = ground_light(light, look);
  const auto seed = static_cast<std::uint32_t>(opts_.texture_seed) + look.texture_salt;
  const auto bark_scale = static_cast<float>(look.bark_scale);
  const auto leaf_scale = static_cast<float>(6.0 * look.foliage_scale);
  const double inv_fx = 1.0 / K.fx_px, inv_fy = 1.0 / K.fy_px;
  const Vec3& sun = light.sun_dir_world;

  const detail::TileGrid grid =
      detail::cull_into_tiles(forest, K, T_world_camera, range, light.bare_trees, opts_.tile_px);
  const detail::Haze haze(light, range);
  const bool flat_ground_below = ground.flat() && o.z() > 0;

  Frame frame;
  frame.bgr.create(H, W, CV_8UC3);
  frame.depth_m.create(H, W, CV_32FC1);
  frame.classes.create(H, W, CV_8UC1);

  const detail::SurfaceNoise noise;
  const detail::NearShader near_shader(light, haze);
  float bark_bgr[3], foliage_bgr[3];
  for (int k = 0; k < 3; ++k) {
    bark_bgr[k] = static_cast<float>(light.bark_rgb[2 - k]);
    foliage_bgr[k] = static_cast<float>(light.foliage_rgb[2 - k]);
  }
  std::vector<double> xc(static_cast<std::size_t>(W));
  for (int u = 0; u < W; ++u) xc[static_cast<std::size_t>(u)] = (u + 0.5 - K.cx_px) * inv_fx;

  // Bands of tiles [bands.start, bands.end), on OpenCV's threads (cv::setNumThreads; 0 renders
  // them in turn here); each stripe has its own flat-ground stepper and row buffers.
  auto render_bands = [&](const cv::Range& bands) {
    std::optional<detail::FlatGround> flat;
    if (flat_ground_below) flat.emplace(*ground_, haze, ground_lit, K, T_world_camera, range);
#if THICKET_UNDULATING_GROUND_AVX2
    std::optional<detail::UndulatingGround> wavy;
    if (detail::UndulatingGround::usable(ground, K, o)) {
      wavy.emplace(ground, *ground_, haze, ground_lit, K, T_world_camera, range);
    }
    const bool stepped = flat.has_value() || wavy.has_value();
#else
    const bool stepped = flat.has_value();
#endif
    // The pixels [u0, u1) of row v that no obstacle may cover, by the ground's stepper.
    auto step_ground = [&](int v, int u0, int u1, cv::Vec3b* bgr, float* depth, uchar* cls,
                           int* missed) {
#if THICKET_UNDULATING_GROUND_AVX2
      if (wavy) return wavy->run(u0, u1, bgr, depth, cls, missed);
#endif
      return flat->run(v, u0, u1, bgr, depth, cls, missed);
    };
    // One pixel in general: the ground, then the spans nearest first.
    auto trace = [&](int u, int v, const Span* spans, const Span* spans_end, cv::Vec3b* bgr,
                     float* depth, uchar* cls) {
      const Vec3 d_c(xc[static_cast<std::size_t>(u)], (v + 0.5 - K.cy_px) * inv_fy, 1.0);
      const double inv_norm = 1.0 / d_c.norm();
      const Vec3 d = R * (d_c * inv_norm);
      double t_best = range;
      int best = -2;  // -2 sky, -1 ground, else a slot of grid.prims
      bool best_cap = false;
      Vec3 normal = Vec3::UnitZ();
      if (ground.flat() && d.z() < 0 && o.z() > 0) {
        const double t = -o.z() / d.z();
        if (t < t_best) t_best = t, best = -1;
      }
      for (const Span* s = spans; s != spans_end; ++s) {
        if (s->lower_bound_m >= t_best) break;
        if (u < s->lo || u > s->hi) continue;
        double t;
        bool cap;
        if (grid.prims[s->slot].hit(d, t_best, t, cap)) {
          t_best = t, best = static_cast<int>(s->slot), best_cap = cap;
        }
      }
      // Undulating ground after the obstacles: only nearer than the nearest of them (the
      // stepper's crossing where it is clear of them; within a millimetre, the exact one).
      if (!ground.flat()) {
        float tg = NAN, gx = 0, gy = 0;
#if THICKET_UNDULATING_GROUND_AVX2
        const bool stepped_hit = wavy && wavy->ground(u, tg, gx, gy);
#else
        const bool stepped_hit = false;
#endif
        constexpr double kMarginM = 1e-3;
        if (stepped_hit && tg < t_best - kMarginM) {
#if THICKET_UNDULATING_GROUND_AVX2
          if (wavy->shade(u, bgr, depth, cls)) return;  // alike on every path, as flat ground
#endif
          t_best = tg, best = -1, best_cap = false;
          normal = Vec3(-gx, -gy, 1).normalized();
        } else if (!(std::isinf(tg) || (stepped_hit && tg > t_best + kMarginM))) {
          if (auto g = ground.intersect(core::Ray{o, d}, t_best)) {
            t_best = g->t, best = -1, normal = g->normal, best_cap = false;
          }
        }
      }
      // Flat ground shades alike on every path.
      if (best == -1 && flat && flat->pixel(u, v, bgr + u, depth + u, cls + u)) return;
      if (best == -2) {
        bgr[u] = detail::to_bgr8(detail::sky_color(light, d));
        depth[u] = std::numeric_limits<float>::infinity();
        cls[u] = static_cast<uchar>(PixelClass::kSky);
        return;
      }
      const Vec3 p = o + t_best * d;
      depth[u] = static_cast<float>(t_best * inv_norm);
      if (best == -1) {
        const Vec3 albedo =
            ground_->albedo(p.x(), p.y(), t_best * inv_fx / std::max(0.1, std::abs(d.dot(normal))));
        cls[u] = static_cast<uchar>(PixelClass::kGround);
        const double lambert = std::max(0.0, normal.dot(sun));
        bgr[u] = detail::to_bgr8(haze.apply(
            albedo.cwiseProduct(ground_lit.ambient_rgb + ground_lit.sun_rgb * lambert), t_best, d));
        return;
      }
      const float px = static_cast<float>(p.x()), py = static_cast<float>(p.y()),
                  pz = static_cast<float>(p.z());
      const detail::CameraPrimitive& prim = grid.prims[static_cast<std::size_t>(best)];
      normal = prim.normal(d, t_best, best_cap);
      const float* base = bark_bgr;
      float scale = 0;
      if (prim.kind == world::ObstacleKind::kFoliage) {
        const float n = noise.foliage(px * leaf_scale, py * leaf_scale, pz * leaf_scale, seed + 2);
        base = foliage_bgr, scale = static_cast<float>(prim.tint * (0.45 + 1.0 * n));
        cls[u] = static_cast<uchar>(PixelClass::kFoliage);
      } else {
        // Bark streaks, fixed in world coordinates: around a trunk x and y vary together,
        // so two skew mixes of them with height make the texture.
        const float bx = px * bark_scale, by = py * bark_scale, bz = pz * bark_scale;
        const float n = noise.pair(0.65f, 14 * (0.8f * bx + 0.6f * by), 1.2f * bz, seed + 3, 0.35f,
                                   40 * (0.6f * bx - 0.8f * by), 8 * bz, seed + 4);
        scale = static_cast<float>(prim.tint * (0.55 + 0.9 * n));
        const bool trunk = prim.kind == world::ObstacleKind::kTrunk;
        cls[u] = static_cast<uchar>(trunk ? PixelClass::kTrunk : PixelClass::kBranch);
      }
      const double lambert = std::max(0.0, normal.dot(sun));
      if (t_best < haze.near_limit()) {
        const float albedo[4] = {base[0] * scale, base[1] * scale, base[2] * scale, 0};
        bgr[u] = near_shader(albedo, static_cast<float>(lambert), static_cast<float>(t_best));
        return;
      }
      const Vec3 albedo = Vec3(base[2], base[1], base[0]) * static_cast<double>(scale);
      bgr[u] = detail::to_bgr8(
          haze.apply(albedo.cwiseProduct(light.ambient_rgb + light.sun_rgb * lambert), t_best, d));
    };

    // Band by band of tiles: each tile's candidates cut to the pixels of each row they may
    // cover, then row by row: runs of pixels that none covers are ground or sky, the others
    // are traced.
    const int T = grid.tile_px;
    const auto nx1 = static_cast<std::size_t>(grid.nx) + 1;
    std::vector<std::vector<Span>> spans(static_cast<std::size_t>(T));
    std::vector<std::size_t> first(nx1 * static_cast<std::size_t>(T));
    std::vector<detail::RowMask> covered(static_cast<std::size_t>(T), detail::RowMask(W));
    std::vector<int> missed(static_cast<std::size_t>(W));
    for (int ty = bands.start; ty < bands.end; ++ty) {
      const int v0 = ty * T, v1 = std::min(H, v0 + T);
      for (int r = 0; r < v1 - v0; ++r) {
        spans[static_cast<std::size_t>(r)].clear();
        covered[static_cast<std::size_t>(r)].clear();
      }
      for (int tx = 0; tx < grid.nx; ++tx) {
        for (int r = 0; r < v1 - v0; ++r) {
          first[static_cast<std::size_t>(r) * nx1 + static_cast<std::size_t>(tx)] =
              spans[static_cast<std::size_t>(r)].size();
        }
        const int u0 = tx * T, u1 = std::min(W, u0 + T);
        for (const detail::Candidate& c : grid.at(tx, ty)) {
          const detail::Outline& outline = grid.outlines[c.slot];
          for (int v = std::max(v0, static_cast<int>(c.v_lo)),
                   v_end = std::min(v1 - 1, static_cast<int>(c.v_hi));
               v <= v_end; ++v) {
            int lo, hi;
            if (!c.span(v, u0, u1, outline, lo, hi)) continue;
            const auto r = static_cast<std::size_t>(v - v0);
            spans[r].push_back({c.slot, c.lower_bound_m, lo, hi});
            covered[r].set(lo, hi);
          }
        }
      }
      for (int r = 0; r < v1 - v0; ++r) {
        first[static_cast<std::size_t>(r) * nx1 + nx1 - 1] =
            spans[static_cast<std::size_t>(r)].size();
      }
      for (int v = v0; v < v1; ++v) {
        const auto r = static_cast<std::size_t>(v - v0);
        const Span* row_spans = spans[r].data();
        const std::size_t* row_first = first.data() + r * nx1;
        const detail::RowMask& row_covered = covered[r];
        auto* bgr = frame.bgr.ptr<cv::Vec3b>(v);
        auto* depth = frame.depth_m.ptr<float>(v);
        auto* cls = frame.classes.ptr<uchar>(v);
#if THICKET_UNDULATING_GROUND_AVX2
        if (wavy) wavy->row(v, v > v0);  // warm within a band: alike on any thread count
#endif
        auto trace_covered = [&](int u) {
          const auto tx = static_cast<std::size_t>(u / T);
          trace(u, v, row_spans + row_first[tx], row_spans + row_first[tx + 1], bgr, depth, cls);
        };
        if (!stepped) {
          for (int u = 0; u < W; ++u) trace_covered(u);
          continue;
        }
        for (int u = 0; u < W;) {
          if (row_covered.test(u)) {
            trace_covered(u++);
            continue;
          }
          const int end = row_covered.next(u, true);
          const int n = step_ground(v, u, end, bgr, depth, cls, missed.data());
          for (int k = 0; k < n; ++k) {
            trace(missed[static_cast<std::size_t>(k)], v, nullptr, nullptr, bgr, depth, cls);
          }
          u = end;
        }
      }
    }
  };
  cv::parallel_for_(cv::Range(0, grid.ny), render_bands);
  return frame;
}

StereoFrame Renderer::render_stereo(const world::Forest& forest, const core::PinholeCamera& camera,
                                    const core::Pose& T_world_left) const {
  StereoFrame s;
  s.baseline_m = opts_.stereo_baseline_m;
  s.left = render(forest, camera, T_world_left);
  core::Pose T_left_right = core::Pose::Identity();
  T_left_right.translation() = Vec3(opts_.stereo_baseline_m, 0, 0);
  s.right = render(forest, camera, T_world_left * T_left_right);
  return s;
}

}  // namespace thicket::render
