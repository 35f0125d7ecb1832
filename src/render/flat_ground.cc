#include "flat_ground.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core/hal/intrin.hpp>

#include "thicket/render/renderer.h"

namespace thicket::render::detail {

FlatGround::FlatGround(const GroundTexture& texture, const Haze& haze, const Illumination& light,
                       const core::PinholeIntrinsics& K, const core::Pose& T_world_camera,
                       double range_m)
    : texture_(texture),
      haze_(haze),
      K_(K),
      R_(T_world_camera.linear()),
      step_(R_.col(0) / K.fx_px) {
  const core::Vec3 o = T_world_camera.translation();
  ox_ = static_cast<float>(o.x()), oy_ = static_cast<float>(o.y()), oz_ = static_cast<float>(o.z());
  sx_ = static_cast<float>(step_.x()), sy_ = static_cast<float>(step_.y()),
  sz_ = static_cast<float>(step_.z());
  xc0_ = static_cast<float>((0.5 - K.cx_px) / K.fx_px);
  inv_fx_ = static_cast<float>(1.0 / K.fx_px);
  inv_fx_oz_ = static_cast<float>(1.0 / (K.fx_px * o.z()));
  range_ = static_cast<float>(range_m);
  // Flat ground faces straight up: one Lambert term for all of it.
  light_rgb_ = light.ambient_rgb + light.sun_rgb * std::max(0.0, light.sun_dir_world.z());
  for (int k = 0; k < 3; ++k) {
    light_[k] = static_cast<float>(light_rgb_[2 - k]);
    haze_rgb_[k] = static_cast<float>(light.sky_horizon_rgb[2 - k]);
  }
}

FlatGround::Row FlatGround::row(int v) const {
  const double yc = (v + 0.5 - K_.cy_px) / K_.fy_px;
  Row r;
  r.start = R_ * core::Vec3((0.5 - K_.cx_px) / K_.fx_px, yc, 1.0);
  r.rx = static_cast<float>(r.start.x()), r.ry = static_cast<float>(r.start.y()),
  r.rz = static_cast<float>(r.start.z());
  r.yc2 = static_cast<float>(yc * yc);
  return r;
}

void FlatGround::shade(const Row& r, int u, float t, float z, const float a[3], cv::Vec3b* bgr,
                       float* depth, uchar* cls) const {
  if (t < haze_.near_limit()) {
    const float keep = haze_.keep(t), away = 1.0f - keep;
    bgr[u] = cv::Vec3b(static_cast<uchar>(std::min(
                           255.0f, 255.0f * (a[0] * light_[0] * keep + haze_rgb_[0] * away))),
                       static_cast<uchar>(std::min(
                           255.0f, 255.0f * (a[1] * light_[1] * keep + haze_rgb_[1] * away))),
                       static_cast<uchar>(std::min(
                           255.0f, 255.0f * (a[2] * light_[2] * keep + haze_rgb_[2] * away))));
  } else {
    const Vec3 d = (r.start + static_cast<double>(u) * step_).normalized();
    bgr[u] = to_bgr8(haze_.apply(Vec3(a[2], a[1], a[0]).cwiseProduct(light_rgb_), t, d));
  }
  depth[u] = z;
  cls[u] = static_cast<uchar>(PixelClass::kGround);
}

bool FlatGround::pixel(const Row& r, int u, cv::Vec3b* bgr, float* depth, uchar* cls) {
  const auto fu = static_cast<float>(u);
  const float dz = r.rz + sz_ * fu;
  const float z = -oz_ / dz;  // depth along the optical axis
  const float xc = xc0_ + inv_fx_ * fu;
  const float n2 = 1.0f + xc * xc + r.yc2;
  const float t = z * std::sqrt(n2);
  if (!(dz < 0 && t < range_)) return false;
  const float foot = z * z * n2 * inv_fx_oz_;  // t / (fx cos(incidence))
  if (!sampler_.fits(foot)) sampler_ = texture_.sampler(foot);
  float a[3];
  GroundTexture::albedo_bgr(sampler_, ox_ + z * (r.rx + sx_ * fu), oy_ + z * (r.ry + sy_ * fu), a);
  shade(r, u, t, z, a, bgr, depth, cls);
  return true;
}

bool FlatGround::pixel(int u, int v, cv::Vec3b* bgr, float* depth, uchar* cls) {
  if (v != row_v_) row_ = row(v), row_v_ = v;
  return pixel(row_, u, bgr - u, depth - u, cls - u);
}

void FlatGround::run(int v, int u0, int u1, cv::Vec3b* bgr, float* depth, uchar* cls,
                     const std::function<void(int, int)>& miss) {
  const Row r = row(v);
  int u = u0;
#if CV_SIMD128
  using cv::v_float32x4;
  const v_float32x4 v_rz = cv::v_setall_f32(r.rz), v_sz = cv::v_setall_f32(sz_),
                    v_oz = cv::v_setall_f32(-oz_);
  const v_float32x4 v_xc0 = cv::v_setall_f32(xc0_), v_ifx = cv::v_setall_f32(inv_fx_);
  const v_float32x4 v_one = cv::v_setall_f32(1.0f), v_yc2 = cv::v_setall_f32(r.yc2);
  const v_float32x4 v_zero = cv::v_setzero_f32();
  const v_float32x4 v_near = cv::v_setall_f32(haze_.near_limit()),
                    v_k = cv::v_setall_f32(inv_fx_oz_);
  const v_float32x4 v_rx = cv::v_setall_f32(r.rx), v_sx = cv::v_setall_f32(sx_),
                    v_ox = cv::v_setall_f32(ox_);
  const v_float32x4 v_ry = cv::v_setall_f32(r.ry), v_sy = cv::v_setall_f32(sy_),
                    v_oy = cv::v_setall_f32(oy_);
  const v_float32x4 v255 = cv::v_setall_f32(255.0f), half = cv::v_setall_f32(0.5f);
  const cv::v_int32x4 one_i = cv::v_setall_s32(1);
  for (; u + 4 <= u1; u += 4) {
    const v_float32x4 fu(static_cast<float>(u), static_cast<float>(u + 1),
                         static_cast<float>(u + 2), static_cast<float>(u + 3));
    const v_float32x4 dz = v_rz + v_sz * fu;
    const v_float32x4 z = v_oz / dz;
    const v_float32x4 xc = v_xc0 + v_ifx * fu;
    const v_float32x4 n2 = v_one + xc * xc + v_yc2;
    const v_float32x4 t = z * cv::v_sqrt(n2);
    const v_float32x4 foot = z * z * n2 * v_k;
    const float foot0 = cv::v_reduce_min(foot);
    if (!sampler_.fits(foot0)) sampler_ = texture_.sampler(foot0);
    const v_float32x4 lo = cv::v_setall_f32(static_cast<float>(sampler_.foot_lo_m));
    const v_float32x4 hi = cv::v_setall_f32(static_cast<float>(std::min(sampler_.foot_hi_m, 1e30)));
    const v_float32x4 ok = (dz < v_zero) & (t < v_near) & (foot >= lo) & (foot < hi);
    if (!cv::v_check_all(ok)) {  // mixed levels, far haze or a miss: one at a time
      for (int k = 0; k < 4; ++k) {
        if (!pixel(r, u + k, bgr, depth, cls)) miss(u + k, v);
      }
      continue;
    }
    const v_float32x4 wx = v_ox + z * (v_rx + v_sx * fu), wy = v_oy + z * (v_ry + v_sy * fu);
    // Texel corners and weights, as detail::bilinear() computes them.
    auto corners = [&](const GroundTexture::Level& l, int c0[4], int c1[4], int r0[4], int r1[4],
                       float wu[4], float wv[4]) {
      const v_float32x4 tu = wx * cv::v_setall_f32(l.texels_per_m_x) - half;
      const v_float32x4 tv = (v_zero - wy) * cv::v_setall_f32(l.texels_per_m_y) - half;
      const cv::v_int32x4 iu = cv::v_floor(tu), iv = cv::v_floor(tv);
      cv::v_store(wu, tu - cv::v_cvt_f32(iu)), cv::v_store(wv, tv - cv::v_cvt_f32(iv));
      const cv::v_int32x4 mx = cv::v_setall_s32(l.mask_x), my = cv::v_setall_s32(l.mask_y);
      cv::v_store(c0, iu & mx), cv::v_store(c1, (iu + one_i) & mx);
      cv::v_store(r0, iv & my), cv::v_store(r1, (iv + one_i) & my);
    };
    int c0[4], c1[4], r0[4], r1[4], mc0[4], mc1[4], mr0[4], mr1[4];
    float wu[4], wv[4], mwu[4], mwv[4], zs[4], ts[4], keep[4];
    corners(*sampler_.tex, c0, c1, r0, r1, wu, wv);
    corners(*sampler_.mod, mc0, mc1, mr0, mr1, mwu, mwv);
    cv::v_store(zs, z), cv::v_store(ts, t);
    for (int k = 0; k < 4; ++k) keep[k] = haze_.keep(ts[k]);
    // The four pixels side by side in each vector: gather texels, split channels, lerp.
    const cv::Mat& tex = sampler_.tex->image;
    const cv::Mat& mod = sampler_.mod->image;
    std::uint32_t q00[4], q01[4], q10[4], q11[4];
    float g00[4], g01[4], g10[4], g11[4];
    for (int k = 0; k < 4; ++k) {
      const uchar* t0 = tex.ptr<uchar>(r0[k]);
      const uchar* t1 = tex.ptr<uchar>(r1[k]);
      std::memcpy(&q00[k], t0 + 4 * c0[k], 4), std::memcpy(&q01[k], t0 + 4 * c1[k], 4);
      std::memcpy(&q10[k], t1 + 4 * c0[k], 4), std::memcpy(&q11[k], t1 + 4 * c1[k], 4);
      const float* m0 = mod.ptr<float>(mr0[k]);
      const float* m1 = mod.ptr<float>(mr1[k]);
      g00[k] = m0[mc0[k]], g01[k] = m0[mc1[k]], g10[k] = m1[mc0[k]], g11[k] = m1[mc1[k]];
    }
    const v_float32x4 fu4 = cv::v_load(wu), fv4 = cv::v_load(wv);
    const v_float32x4 mfu4 = cv::v_load(mwu), mfv4 = cv::v_load(mwv);
    const v_float32x4 m00 = cv::v_load(g00), m01 = cv::v_load(g01), m10 = cv::v_load(g10),
                      m11 = cv::v_load(g11);
    const v_float32x4 m_top = m00 + (m01 - m00) * mfu4, m_bottom = m10 + (m11 - m10) * mfu4;
    const v_float32x4 m = m_top + (m_bottom - m_top) * mfv4;
    const cv::v_uint32x4 w00 = cv::v_load(q00), w01 = cv::v_load(q01), w10 = cv::v_load(q10),
                         w11 = cv::v_load(q11);
    const cv::v_uint32x4 byte = cv::v_setall_u32(0xFF);
    const v_float32x4 keep4 = cv::v_load(keep), away4 = v_one - keep4;
    int out[3][4];
    for (int ch = 0; ch < 3; ++ch) {
      auto channel = [&](const cv::v_uint32x4& w) {
        const cv::v_uint32x4 shifted = ch == 0 ? w : (ch == 1 ? (w >> 8) : (w >> 16));
        return cv::v_cvt_f32(cv::v_reinterpret_as_s32(shifted & byte));
      };
      const v_float32x4 p00 = channel(w00), p01 = channel(w01), p10 = channel(w10),
                        p11 = channel(w11);
      const v_float32x4 top = p00 + (p01 - p00) * fu4, bottom = p10 + (p11 - p10) * fu4;
      const v_float32x4 albedo = (top + (bottom - top) * fv4) * m;
      const v_float32x4 value =
          cv::v_min(v255, v255 * (albedo * cv::v_setall_f32(light_[ch]) * keep4 +
                                  cv::v_setall_f32(haze_rgb_[ch]) * away4));
      cv::v_store(out[ch], cv::v_trunc(value));
    }
    for (int k = 0; k < 4; ++k) {
      bgr[u + k] = cv::Vec3b(static_cast<uchar>(out[0][k]), static_cast<uchar>(out[1][k]),
                             static_cast<uchar>(out[2][k]));
      depth[u + k] = zs[k];
      cls[u + k] = static_cast<uchar>(PixelClass::kGround);
    }
  }
#endif
  for (; u < u1; ++u) {
    if (!pixel(r, u, bgr, depth, cls)) miss(u, v);
  }
}

}  // namespace thicket::render::detail
