#include "thicket/render/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/random.h"
#include "thicket/render/noise.h"

#include <opencv2/core/hal/intrin.hpp>

namespace thicket::render {

using core::Mat3;
using world::Primitive;

void describe(core::ConfigSchema& s, const std::string& p, RenderOptions& o) {
  s.add(p + ".illumination", &o.illumination, "", "illumination preset")
      .one_of(illumination_names());
  s.add(p + ".max_range_m", &o.max_range_m, "m", "farther surfaces render as sky").min(1);
  s.add(p + ".tile_px", &o.tile_px, "px", "side of the screen tiles used for culling")
      .min(4)
      .max(128);
  s.add(p + ".ground_image", &o.ground_image, "", "external ground texture image (\"\": procedural)");
  s.add(p + ".ground_image_gsd_m", &o.ground_image_gsd_m, "m/px", "ground sample distance of ground_image")
      .min(0.001, false);
  s.add(p + ".stereo_baseline_m", &o.stereo_baseline_m, "m", "baseline of the stereo pair")
      .min(0.01)
      .max(2);
  s.add(p + ".texture_seed", &o.texture_seed, "", "seed of the procedural textures").min(0);
}

cv::Mat colorize_classes(const cv::Mat& classes) {
  static const cv::Vec3b palette[] = {{40, 70, 120},  {30, 140, 230}, {40, 170, 40},
                                      {140, 140, 140}, {235, 200, 130}};
  cv::Mat out(classes.size(), CV_8UC3);
  for (int r = 0; r < classes.rows; ++r) {
    for (int c = 0; c < classes.cols; ++c) {
      out.at<cv::Vec3b>(r, c) = palette[std::min<int>(classes.at<uchar>(r, c), 4)];
    }
  }
  return out;
}

namespace {

GroundTexture make_ground(const RenderOptions& o, const Illumination& light) {
  const auto seed = static_cast<std::uint32_t>(o.texture_seed);
  if (!o.ground_image.empty()) return GroundTexture::from_image(o.ground_image, o.ground_image_gsd_m, seed);
  return GroundTexture::procedural(light, seed);
}

struct Candidate {
  std::uint32_t prim;
  float lower_bound_m;                // no point of the primitive is nearer the camera than this
  std::int16_t u_lo, u_hi, v_lo, v_hi;  // pixels whose centre may see it (inclusive)
  bool covers(int u, int v) const { return u >= u_lo && u <= u_hi && v >= v_lo && v <= v_hi; }
};

// Pixel interval [lo, hi) covered along one image axis by a sphere in front of the camera.
void sphere_extent(double a, double z, double r, double f, double c0, double& lo, double& hi) {
  const double theta = std::atan2(a, z);
  const double alpha = std::asin(std::min(1.0, r / std::sqrt(a * a + z * z)));
  lo = f * std::tan(theta - alpha) + c0;
  hi = f * std::tan(theta + alpha) + c0;
}

}  // namespace

Renderer::Renderer(const RenderOptions& opts)
    : opts_(opts),
      light_(illumination_preset(opts.illumination)),
      ground_(make_ground(opts, light_)) {}

Vec3 Renderer::sky(const Vec3& d) const {
  const double e = std::max(0.0, d.z());
  Vec3 c = light_.sky_horizon_rgb + (light_.sky_zenith_rgb - light_.sky_horizon_rgb) * std::sqrt(e);
  double g = std::max(0.0, d.dot(light_.sun_dir_world));
  const double g2 = g * g, g4 = g2 * g2, g8 = g4 * g4;
  double g512 = g8;
  for (int i = 0; i < 6; ++i) g512 *= g512;  // g^512
  return c + light_.sun_rgb * (0.25 * g8 + 4.0 * g512);
}

Frame Renderer::render(const world::Forest& forest, const core::PinholeCamera& camera,
                       const core::Pose& T_world_camera) const {
  const auto& K = camera.intrinsics();
  const int W = K.width_px, H = K.height_px, T = opts_.tile_px;
  const int ntx = (W + T - 1) / T, nty = (H + T - 1) / T;
  const Mat3 R = T_world_camera.linear();
  const Mat3 Rt = R.transpose();
  const Vec3 o = T_world_camera.translation();
  const double range = opts_.max_range_m;
  const bool skip_crowns = light_.bare_trees;
  const auto& prims = forest.primitives();
  constexpr double kNear = 0.01;

  // Inward normals of the four side planes of the view frustum, camera frame.
  const Vec3 planes[4] = {Vec3(K.fx_px, 0, K.cx_px).normalized(),
                          Vec3(-K.fx_px, 0, W - K.cx_px).normalized(),
                          Vec3(0, K.fy_px, K.cy_px).normalized(),
                          Vec3(0, -K.fy_px, H - K.cy_px).normalized()};
  auto outside = [&](const Vec3& a, const Vec3& b, double r) {
    if (std::max(a.z(), b.z()) < -r) return true;
    for (const Vec3& n : planes) {
      if (std::max(n.dot(a), n.dot(b)) < -r) return true;
    }
    return false;
  };

  // Tangent of the widest ray of the image from the optical axis.
  const double max_dir_tan = std::hypot(std::max(K.cx_px, W - K.cx_px) / K.fx_px,
                                        std::max(K.cy_px, H - K.cy_px) / K.fy_px);

  std::vector<std::vector<Candidate>> tiles(static_cast<std::size_t>(ntx * nty));
  // Pixel (u, v) sees [u0, u1] x [v0, v1] only if its centre lies inside, so u in
  // [floor(u0), floor(u1)].
  auto add_bbox = [&](std::uint32_t idx, float lb, double u0, double u1, double v0, double v1) {
    if (!(u1 >= 0 && v1 >= 0 && u0 < W && v0 < H)) return;
    const auto lo_u = static_cast<std::int16_t>(std::floor(std::max(u0, 0.0)));
    const auto hi_u = static_cast<std::int16_t>(std::floor(std::min(u1, W - 0.5)));
    const auto lo_v = static_cast<std::int16_t>(std::floor(std::max(v0, 0.0)));
    const auto hi_v = static_cast<std::int16_t>(std::floor(std::min(v1, H - 0.5)));
    for (int ty = lo_v / T; ty <= hi_v / T; ++ty) {
      for (int tx = lo_u / T; tx <= hi_u / T; ++tx) {
        tiles[static_cast<std::size_t>(ty * ntx + tx)].push_back({idx, lb, lo_u, hi_u, lo_v, hi_v});
      }
    }
  };
  const double full = 1e9;
  for (const world::TreeBounds& tb : forest.tree_bounds()) {
    const double dxy = (tb.center_xy - o.head<2>()).norm() - tb.radius_xy_m;
    if (dxy > range) continue;
    const Vec3 a_c = Rt * (Vec3(tb.center_xy.x(), tb.center_xy.y(), tb.z_min_m) - o);
    const Vec3 b_c = Rt * (Vec3(tb.center_xy.x(), tb.center_xy.y(), tb.z_max_m) - o);
    if (outside(a_c, b_c, tb.radius_xy_m)) continue;
    for (std::uint32_t k = tb.first; k < tb.first + tb.count; ++k) {
      const Primitive& p = prims[k];
      if (skip_crowns && p.crown) continue;
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      double r = 0;
      if (p.shape == Primitive::Shape::kCylinder) {
        a = Rt * (p.cylinder.a - o), b = Rt * (p.cylinder.b - o), r = p.cylinder.radius_m;
      } else {
        a = b = Rt * (p.sphere.center - o), r = p.sphere.radius_m;
      }
      if (outside(a, b, r)) continue;
      // Distance from the camera to the capsule around the primitive.
      const Vec3 ab = b - a;
      const double l2 = ab.squaredNorm();
      const double s = l2 > 0 ? std::clamp(-a.dot(ab) / l2, 0.0, 1.0) : 0.0;
      const double lb = std::max(0.0, (a + s * ab).norm() - r);
      if (lb > range) continue;
      // Clip the axis to z >= near + r. The part cut off has surface points only up to
      // z_cut = (its highest axis z) + r; it is unseen when z_cut <= near or when even its
      // nearest point to the optical axis projects outside the image from there.
      const double zc = kNear + r;
      if (std::min(a.z(), b.z()) < zc) {
        const bool a_cut = a.z() < zc;
        const Vec3 lo_end = a_cut ? a : b, hi_end = a_cut ? b : a;
        const Vec3 cut = hi_end.z() > zc ? lo_end + (hi_end - lo_end) * ((zc - lo_end.z()) / (hi_end.z() - lo_end.z()))
                                         : hi_end;
        const core::Vec2 p0 = lo_end.head<2>(), p1 = cut.head<2>();
        const double l = (p1 - p0).squaredNorm();
        const double s2 = l > 0 ? std::clamp(-p0.dot(p1 - p0) / l, 0.0, 1.0) : 0.0;
        const double lateral = (p0 + s2 * (p1 - p0)).norm() - r;
        const double z_cut = cut.z() + r;
        const bool cut_unseen = z_cut <= kNear || (lateral > 0 && lateral > max_dir_tan * z_cut);
        if (!cut_unseen) {
          add_bbox(k, static_cast<float>(lb), -full, full, -full, full);
          continue;
        }
        if (hi_end.z() <= zc) continue;  // nothing of it in view
        (a_cut ? a : b) = cut;
      }
      double u0 = full, u1 = -full, v0 = full, v1 = -full;
      for (const Vec3* e : {&a, &b}) {
        double lo, hi;
        sphere_extent(e->x(), e->z(), r, K.fx_px, K.cx_px, lo, hi);
        u0 = std::min(u0, lo), u1 = std::max(u1, hi);
        sphere_extent(e->y(), e->z(), r, K.fy_px, K.cy_px, lo, hi);
        v0 = std::min(v0, lo), v1 = std::max(v1, hi);
      }
      add_bbox(k, static_cast<float>(lb), u0, u1, v0, v1);
    }
  }
  for (auto& t : tiles) {
    std::sort(t.begin(), t.end(),
              [](const Candidate& x, const Candidate& y) { return x.lower_bound_m < y.lower_bound_m; });
  }

  Frame frame;
  frame.bgr.create(H, W, CV_8UC3);
  frame.depth_m.create(H, W, CV_32FC1);
  frame.classes.create(H, W, CV_8UC1);
  const world::Ground& ground = forest.ground();
  const std::uint32_t seed = static_cast<std::uint32_t>(opts_.texture_seed);
  const double inv_fx = 1.0 / K.fx_px, inv_fy = 1.0 / K.fy_px;
  const Vec3 sun = light_.sun_dir_world;

  const Vec3 ground_light = light_.ambient_rgb + light_.sun_rgb * std::max(0.0, sun.z());
  const Vec3 haze_rgb = light_.sky_horizon_rgb;
  // Haze, fading fully into the sky at the maximum range.
  // exp(-t / haze distance) tabulated over [0, range].
  constexpr int kHazeSteps = 1024;
  std::array<float, kHazeSteps + 2> keep_table;
  for (int i = 0; i <= kHazeSteps + 1; ++i) {
    keep_table[static_cast<std::size_t>(i)] =
        static_cast<float>(std::exp(-range * i / kHazeSteps / light_.haze_distance_m));
  }
  auto haze = [&](const Vec3& rgb, double t, const Vec3& d) -> Vec3 {
    const double x = std::min(t / range, 1.0) * kHazeSteps;
    const auto i = static_cast<std::size_t>(x);
    const double keep = keep_table[i] + (keep_table[i + 1] - keep_table[i]) * (x - static_cast<double>(i));
    if (t < 0.75 * range) return rgb * keep + haze_rgb * (1 - keep);
    const double fade = std::clamp((range - t) / (0.25 * range), 0.0, 1.0);
    const Vec3 far = haze_rgb * (1 - keep) + rgb * keep;
    return far * fade + sky(d) * (1 - fade);
  };
  auto ground_albedo = [&](const Vec3& p, double footprint_m) -> Vec3 {
    return ground_.albedo(p.x(), p.y(), footprint_m);
  };
  auto put = [](cv::Vec3b& px, const Vec3& rgb) {
    px = cv::Vec3b(static_cast<uchar>(std::clamp(rgb.z() * 255.0, 0.0, 255.0)),
                   static_cast<uchar>(std::clamp(rgb.y() * 255.0, 0.0, 255.0)),
                   static_cast<uchar>(std::clamp(rgb.x() * 255.0, 0.0, 255.0)));
  };

  // One pixel in general: ground, then the tile's primitives nearest first, then shading.
  auto trace = [&](int u, int v, const std::vector<Candidate>& list, cv::Vec3b& bgr, float& depth,
                   uchar& cls) {
    const Vec3 d_c((u + 0.5 - K.cx_px) * inv_fx, (v + 0.5 - K.cy_px) * inv_fy, 1.0);
    const double inv_norm = 1.0 / d_c.norm();
    const Vec3 d = R * (d_c * inv_norm);
    const core::Ray ray{o, d};
    double t_best = range;
    int best = -2;  // -2 sky, -1 ground, else primitive
    Vec3 normal = Vec3::UnitZ();
    if (ground.flat()) {
      if (d.z() < 0 && o.z() > 0) {
        const double t = -o.z() / d.z();
        if (t < t_best) t_best = t, best = -1;
      }
    } else if (auto g = ground.intersect(ray, t_best)) {
      t_best = g->t, best = -1, normal = g->normal;
    }
    for (const Candidate& c : list) {
      if (c.lower_bound_m >= t_best) break;
      if (!c.covers(u, v)) continue;
      if (auto hit = world::intersect(ray, prims[c.prim], 0.0, t_best)) {
        t_best = hit->t, best = static_cast<int>(c.prim), normal = hit->normal;
      }
    }
    if (best == -2) {
      put(bgr, sky(d));
      depth = std::numeric_limits<float>::infinity();
      cls = static_cast<uchar>(PixelClass::kSky);
      return;
    }
    const Vec3 p = o + t_best * d;
    const float px = static_cast<float>(p.x()), py = static_cast<float>(p.y()),
                pz = static_cast<float>(p.z());
    Vec3 albedo = Vec3::Zero();
    if (best == -1) {
      albedo = ground_albedo(p, t_best * inv_fx / std::max(0.1, std::abs(d.dot(normal))));
      cls = static_cast<uchar>(PixelClass::kGround);
    } else {
      const Primitive& prim = prims[static_cast<std::size_t>(best)];
      const std::uint64_t id = forest.trees()[prim.tree].stem.id;
      const double tint = 0.8 + 0.4 * core::hash_to_unit(core::mix64(id));
      if (prim.kind == world::ObstacleKind::kFoliage) {
        const float n = value_noise3(px * 6, py * 6, pz * 6, seed + 2);
        albedo = light_.foliage_rgb * (tint * (0.45 + 1.0 * n));
        cls = static_cast<uchar>(PixelClass::kFoliage);
      } else {
        // Bark: streaks along the trunk, fixed in world coordinates.
        // Around a trunk, x and y vary together: two skew mixes of them give streaks.
        const float n = 0.65f * value_noise2(14 * (0.8f * px + 0.6f * py), 1.2f * pz, seed + 3) +
                        0.35f * value_noise2(40 * (0.6f * px - 0.8f * py), 8 * pz, seed + 4);
        albedo = light_.bark_rgb * (tint * (0.55 + 0.9 * n));
        const bool trunk = prim.kind == world::ObstacleKind::kTrunk;
        cls = static_cast<uchar>(trunk ? PixelClass::kTrunk : PixelClass::kBranch);
      }
    }
    const double lambert = std::max(0.0, normal.dot(sun));
    put(bgr, haze(albedo.cwiseProduct(light_.ambient_rgb + light_.sun_rgb * lambert), t_best, d));
    depth = static_cast<float>(t_best * inv_norm);
  };

  // Flat ground: a run of pixels steps along the ground with one division each, shaded in
  // float with the haze table; rays that miss the ground within range are traced.
  const float lr = static_cast<float>(ground_light.x()), lg = static_cast<float>(ground_light.y()),
              lb = static_cast<float>(ground_light.z());
  const float hr = static_cast<float>(haze_rgb.x()), hg = static_cast<float>(haze_rgb.y()),
              hb = static_cast<float>(haze_rgb.z());
  const float table_scale = static_cast<float>(kHazeSteps / range);
  const float near_limit = static_cast<float>(0.75 * range);
  const auto ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
  const Vec3 step = R.col(0) * inv_fx;  // direction change per pixel along a row
  const auto sx = static_cast<float>(step.x()), sy = static_cast<float>(step.y()),
             sz = static_cast<float>(step.z());
  const auto inv_fx_oz = static_cast<float>(1.0 / (K.fx_px * o.z()));
  const auto range_f = static_cast<float>(range);
  GroundTexture::Sampler sampler;
  auto ground_run = [&](int v, int u0, int u1, const std::vector<Candidate>& list) {
    const double yc = (v + 0.5 - K.cy_px) * inv_fy;
    // Direction (unnormalised, camera z = 1) at pixel u is row + u * step.
    const Vec3 row = R * Vec3((0.5 - K.cx_px) * inv_fx, yc, 1.0);
    const auto rx = static_cast<float>(row.x()), ry = static_cast<float>(row.y()),
               rz = static_cast<float>(row.z());
    const auto yc2 = static_cast<float>(yc * yc);
    auto* bgr = frame.bgr.ptr<cv::Vec3b>(v);
    auto* depth = frame.depth_m.ptr<float>(v);
    auto* cls = frame.classes.ptr<uchar>(v);
    const auto xc0 = static_cast<float>((0.5 - K.cx_px) * inv_fx);
    const auto inv_fx_f = static_cast<float>(inv_fx);
    auto shade = [&](int u, float t, float z, const float a[3]) {
      if (t < near_limit) {
        const float x = t * table_scale;
        const auto i = static_cast<std::size_t>(x);
        const float keep = keep_table[i] + (keep_table[i + 1] - keep_table[i]) * (x - static_cast<float>(i));
        const float away = 1.0f - keep;
        bgr[u] = cv::Vec3b(static_cast<uchar>(std::min(255.0f, 255.0f * (a[0] * lb * keep + hb * away))),
                           static_cast<uchar>(std::min(255.0f, 255.0f * (a[1] * lg * keep + hg * away))),
                           static_cast<uchar>(std::min(255.0f, 255.0f * (a[2] * lr * keep + hr * away))));
      } else {
        const Vec3 dw = (row + static_cast<double>(u) * step).normalized();
        put(bgr[u], haze(Vec3(a[2], a[1], a[0]).cwiseProduct(ground_light), t, dw));
      }
      depth[u] = z;
      cls[u] = static_cast<uchar>(PixelClass::kGround);
    };
    auto pixel = [&](int u) {
      const auto fu = static_cast<float>(u);
      const float dz = rz + sz * fu;
      const float z = -oz / dz;  // depth along the optical axis
      const float xc = xc0 + inv_fx_f * fu;
      const float n2 = 1.0f + xc * xc + yc2;
      const float t = z * std::sqrt(n2);
      if (!(dz < 0 && t < range_f)) {
        trace(u, v, list, bgr[u], depth[u], cls[u]);
        return;
      }
      const float foot = z * z * n2 * inv_fx_oz;  // t / (fx cos(incidence))
      if (!sampler.fits(foot)) sampler = ground_.sampler(foot);
      float a[3];
      GroundTexture::albedo_bgr(sampler, ox + z * (rx + sx * fu), oy + z * (ry + sy * fu), a);
      shade(u, t, z, a);
    };
    int u = u0;
#if CV_SIMD128
    // Four pixels at a time while they share the texture levels (the same arithmetic as
    // pixel(), so both give the same image).
    using cv::v_float32x4;
    const v_float32x4 v_rz = cv::v_setall_f32(rz), v_sz = cv::v_setall_f32(sz), v_oz = cv::v_setall_f32(-oz);
    const v_float32x4 v_xc0 = cv::v_setall_f32(xc0), v_ifx = cv::v_setall_f32(inv_fx_f);
    const v_float32x4 v_one = cv::v_setall_f32(1.0f), v_yc2 = cv::v_setall_f32(yc2);
    const v_float32x4 v_zero = cv::v_setzero_f32(), v_range = cv::v_setall_f32(range_f);
    const v_float32x4 v_k = cv::v_setall_f32(inv_fx_oz);
    const v_float32x4 v_rx = cv::v_setall_f32(rx), v_sx = cv::v_setall_f32(sx), v_ox = cv::v_setall_f32(ox);
    const v_float32x4 v_ry = cv::v_setall_f32(ry), v_sy = cv::v_setall_f32(sy), v_oy = cv::v_setall_f32(oy);
    for (; u + 4 <= u1; u += 4) {
      const v_float32x4 fu(static_cast<float>(u), static_cast<float>(u + 1), static_cast<float>(u + 2),
                           static_cast<float>(u + 3));
      const v_float32x4 dz = v_rz + v_sz * fu;
      const v_float32x4 z = v_oz / dz;
      const v_float32x4 xc = v_xc0 + v_ifx * fu;
      const v_float32x4 n2 = v_one + xc * xc + v_yc2;
      const v_float32x4 t = z * cv::v_sqrt(n2);
      const v_float32x4 foot = z * z * n2 * v_k;
      float foot_s[4];
      cv::v_store(foot_s, foot);
      if (!sampler.fits(foot_s[0])) sampler = ground_.sampler(foot_s[0]);
      const v_float32x4 ok = (dz < v_zero) & (t < v_range) &
                             (foot >= cv::v_setall_f32(static_cast<float>(sampler.foot_lo_m))) &
                             (foot < cv::v_setall_f32(static_cast<float>(std::min<double>(sampler.foot_hi_m, 1e30))));
      if (!cv::v_check_all(ok)) {
        for (int k = 0; k < 4; ++k) pixel(u + k);
        continue;
      }
      if (!cv::v_check_all(t < cv::v_setall_f32(near_limit))) {
        float xs[4], ys[4], zs[4], ts[4];
        cv::v_store(xs, v_ox + z * (v_rx + v_sx * fu));
        cv::v_store(ys, v_oy + z * (v_ry + v_sy * fu));
        cv::v_store(zs, z);
        cv::v_store(ts, t);
        for (int k = 0; k < 4; ++k) {
          float a[3];
          GroundTexture::albedo_bgr(sampler, xs[k], ys[k], a);
          shade(u + k, ts[k], zs[k], a);
        }
        continue;
      }
      const v_float32x4 wx = v_ox + z * (v_rx + v_sx * fu), wy = v_oy + z * (v_ry + v_sy * fu);
      // Texel corners and weights, as detail::bilinear() does.
      auto corners = [&](const GroundTexture::Level& l, int c0[4], int c1[4], int r0[4], int r1[4],
                         v_float32x4& wu, v_float32x4& wv) {
        const v_float32x4 half = cv::v_setall_f32(0.5f);
        const v_float32x4 tu = wx * cv::v_setall_f32(l.texels_per_m_x) - half;
        const v_float32x4 tv = (v_zero - wy) * cv::v_setall_f32(l.texels_per_m_y) - half;
        const cv::v_int32x4 iu = cv::v_floor(tu), iv = cv::v_floor(tv);
        wu = tu - cv::v_cvt_f32(iu), wv = tv - cv::v_cvt_f32(iv);
        const cv::v_int32x4 mx = cv::v_setall_s32(l.mask_x), my = cv::v_setall_s32(l.mask_y);
        const cv::v_int32x4 one = cv::v_setall_s32(1);
        cv::v_store(c0, iu & mx), cv::v_store(c1, (iu + one) & mx);
        cv::v_store(r0, iv & my), cv::v_store(r1, (iv + one) & my);
      };
      int c0[4], c1[4], r0[4], r1[4], m_c0[4], m_c1[4], m_r0[4], m_r1[4];
      v_float32x4 wu, wv, m_wu, m_wv;
      corners(*sampler.tex, c0, c1, r0, r1, wu, wv);
      corners(*sampler.mod, m_c0, m_c1, m_r0, m_r1, m_wu, m_wv);
      // Modulation for the four pixels, bilinear across pixels.
      const cv::Mat& mod = sampler.mod->image;
      auto grey = [&](const int* r, const int* c) {
        return v_float32x4(mod.ptr<float>(r[0])[c[0]], mod.ptr<float>(r[1])[c[1]],
                           mod.ptr<float>(r[2])[c[2]], mod.ptr<float>(r[3])[c[3]]);
      };
      const v_float32x4 g00 = grey(m_r0, m_c0), g01 = grey(m_r0, m_c1), g10 = grey(m_r1, m_c0),
                        g11 = grey(m_r1, m_c1);
      const v_float32x4 g_top = g00 + (g01 - g00) * m_wu, g_bottom = g10 + (g11 - g10) * m_wu;
      float m[4], wus[4], wvs[4], zs[4], keep[4];
      cv::v_store(m, g_top + (g_bottom - g_top) * m_wv);
      cv::v_store(wus, wu), cv::v_store(wvs, wv), cv::v_store(zs, z);
      float xs[4];
      cv::v_store(xs, t * cv::v_setall_f32(table_scale));
      for (int k = 0; k < 4; ++k) {
        const auto i = static_cast<std::size_t>(xs[k]);
        keep[k] = keep_table[i] + (keep_table[i + 1] - keep_table[i]) * (xs[k] - static_cast<float>(i));
      }
      // Texels: one pixel a vector of B, G, R, A.
      const cv::Mat& tex = sampler.tex->image;
      const v_float32x4 light4(lb, lg, lr, 0.0f), haze4(hb, hg, hr, 0.0f);
      const v_float32x4 v255 = cv::v_setall_f32(255.0f);
      for (int k = 0; k < 4; ++k) {
        auto texel = [&](int r, int c) {
          return cv::v_cvt_f32(cv::v_reinterpret_as_s32(cv::v_load_expand_q(tex.ptr<uchar>(r) + 4 * c)));
        };
        const v_float32x4 p00 = texel(r0[k], c0[k]), p01 = texel(r0[k], c1[k]);
        const v_float32x4 p10 = texel(r1[k], c0[k]), p11 = texel(r1[k], c1[k]);
        const v_float32x4 fu_k = cv::v_setall_f32(wus[k]), fv_k = cv::v_setall_f32(wvs[k]);
        const v_float32x4 top = p00 + (p01 - p00) * fu_k, bottom = p10 + (p11 - p10) * fu_k;
        const v_float32x4 albedo = (top + (bottom - top) * fv_k) * cv::v_setall_f32(m[k]);
        const v_float32x4 keep_k = cv::v_setall_f32(keep[k]);
        const v_float32x4 rgb = cv::v_min(v255, v255 * (albedo * light4 * keep_k + haze4 * (cv::v_setall_f32(1.0f) - keep_k)));
        float out[4];
        cv::v_store(out, rgb);
        bgr[u + k] = cv::Vec3b(static_cast<uchar>(out[0]), static_cast<uchar>(out[1]), static_cast<uchar>(out[2]));
        depth[u + k] = zs[k];
        cls[u + k] = static_cast<uchar>(PixelClass::kGround);
      }
    }
#endif
    for (; u < u1; ++u) pixel(u);
  };

  const bool flat_ground_below = ground.flat() && o.z() > 0;
  const std::vector<Candidate> kNoCandidates;
  for (int ty = 0; ty < nty; ++ty) {
    for (int tx = 0; tx < ntx; ++tx) {
      const auto& list = tiles[static_cast<std::size_t>(ty * ntx + tx)];
      const int u0 = tx * T, u1 = std::min(W, (tx + 1) * T);
      for (int v = ty * T; v < std::min(H, (ty + 1) * T); ++v) {
        if (list.empty() && flat_ground_below) {
          ground_run(v, u0, u1, list);
          continue;
        }
        auto* bgr = frame.bgr.ptr<cv::Vec3b>(v);
        auto* depth = frame.depth_m.ptr<float>(v);
        auto* cls = frame.classes.ptr<uchar>(v);
        if (!flat_ground_below) {
          for (int u = u0; u < u1; ++u) trace(u, v, list, bgr[u], depth[u], cls[u]);
          continue;
        }
        // Pixels no candidate can cover take the ground run; the others are traced.
        int run = u0;
        for (int u = u0; u < u1; ++u) {
          const bool covered = std::any_of(list.begin(), list.end(), [&](const Candidate& c) { return c.covers(u, v); });
          if (!covered) continue;
          if (run < u) ground_run(v, run, u, kNoCandidates);
          trace(u, v, list, bgr[u], depth[u], cls[u]);
          run = u + 1;
        }
        if (run < u1) ground_run(v, run, u1, kNoCandidates);
      }
    }
  }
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
