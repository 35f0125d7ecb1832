#include "thicket/render/camera_profile.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "camera_rows.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/mwc_normal.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/random.h"

namespace thicket::render {

namespace detail {

const std::int32_t* remap_weight_pairs() {
  static const std::vector<std::int32_t> pairs = [] {
    std::vector<std::int32_t> p(2 * 32 * 32);
    auto pack = [](int lo, int hi) {
      return static_cast<std::int32_t>(static_cast<std::uint32_t>(lo & 0xffff) |
                                       (static_cast<std::uint32_t>(hi) << 16));
    };
    for (int fy = 0; fy < 32; ++fy) {
      for (int fx = 0; fx < 32; ++fx) {
        // (1 - x)(1 - y) ... in 1/32 steps, times 32768: exact, as OpenCV's float products;
        // 32768 saturates to int16 as there.
        const int w00 = std::min((32 - fx) * (32 - fy) * 32, 32767), w01 = fx * (32 - fy) * 32;
        const int w10 = (32 - fx) * fy * 32, w11 = fx * fy * 32;
        const int i = fy * 32 + fx;
        p[static_cast<std::size_t>(2 * i)] = pack(w00, w01);
        p[static_cast<std::size_t>(2 * i + 1)] = pack(w10, w11);
      }
    }
    return p;
  }();
  return pairs.data();
}

}  // namespace detail

const std::vector<std::string>& camera_profile_names() {
  static const std::vector<std::string> names{"clean", "realistic"};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, CameraProfileOptions& o) {
  s.add(p + ".profile", &o.profile, "",
        "clean: the rendered pixels as they are; realistic: blur, vignetting, automatic "
        "exposure, noise and JPEG as below")
      .one_of(camera_profile_names());
  s.add(p + ".exposure_s", &o.exposure_s, "s", "exposure time; the motion during it blurs")
      .min(0)
      .max(0.1);
  s.add(p + ".blur_samples", &o.blur_samples, "", "views averaged over the exposure (1: no blur)")
      .min(1)
      .max(16);
  s.add(p + ".vignetting", &o.vignetting, "",
        "share of brightness lost in the image corners (cos^4 shape)")
      .min(0)
      .max(0.9);
  s.add(p + ".target_grey", &o.target_grey, "DN", "automatic exposure brings the mean grey to this")
      .min(10)
      .max(245);
  s.add(p + ".min_gain", &o.min_gain, "", "least automatic exposure gain").min(0.05).max(1);
  s.add(p + ".max_gain", &o.max_gain, "", "largest automatic exposure gain").min(1).max(64);
  s.add(p + ".electrons_per_dn", &o.electrons_per_dn, "e/DN",
        "photo-electrons per grey level at unit gain (shot noise)")
      .min(1, false)
      .max(1e5);
  s.add(p + ".read_noise_dn", &o.read_noise_dn, "DN", "read noise sigma at unit gain")
      .min(0)
      .max(20);
  s.add(p + ".jpeg_quality", &o.jpeg_quality, "", "JPEG quality of the stream (0: none)")
      .min(0)
      .max(100);
}

CameraProfileOptions uncompressed(CameraProfileOptions opts) {
  opts.jpeg_quality = 0;
  return opts;
}

CameraMotion camera_motion(const core::Pose& T_world_body, const core::Vec3& v_world_m_s,
                           const core::Vec3& omega_body_rad_s, const core::Pose& T_body_camera) {
  const core::Mat3 R_world_camera = T_world_body.linear() * T_body_camera.linear();
  const core::Mat3 R_camera_body = T_body_camera.linear().transpose();
  CameraMotion m;
  m.omega_camera_rad_s = R_camera_body * omega_body_rad_s;
  // The camera's centre moves with the body plus the lever arm's rotation.
  const core::Vec3 lever_world = T_world_body.linear() * T_body_camera.translation();
  const core::Vec3 omega_world = T_world_body.linear() * omega_body_rad_s;
  m.v_camera_m_s = R_world_camera.transpose() * (v_world_m_s + omega_world.cross(lever_world));
  return m;
}

CameraProfile::CameraProfile(const CameraProfileOptions& opts)
    : opts_(core::validated(opts, "render.camera")), clean_(opts.profile == "clean") {}

double CameraProfile::exposure_gain(double mean_grey) const {
  if (!(mean_grey > 0)) return opts_.max_gain;
  return std::clamp(opts_.target_grey / mean_grey, opts_.min_gain, opts_.max_gain);
}

namespace {

// The ideal image averaged over `samples` views spread over the exposure [t - exposure_s, t].
// Pixel (u, v) of the view at t - exposure_s sees the point at the depth of (u, v) at t; where
// that point projects at t gives the pixel's image motion over the exposure, taken as
// straight, and the views sample the ideal image along it. Set up once per frame, then
// blurred band by band of rows (rows()).
class MotionBlur {
 public:
  MotionBlur(const cv::Mat& bgr, const cv::Mat& depth_m, const core::PinholeCamera& cam,
             const CameraMotion& m, double exposure_s, int samples)
      : depth_m_(depth_m), samples_(samples) {
    const core::PinholeIntrinsics& k = cam.intrinsics();
    const double w = m.omega_camera_rad_s.norm();
    const Eigen::Matrix3f R =
        (w > 0 ? Eigen::AngleAxisd(-w * exposure_s, m.omega_camera_rad_s / w).toRotationMatrix()
               : core::Mat3::Identity())
            .cast<float>();
    const Eigen::Vector3f c = (-exposure_s * m.v_camera_m_s).cast<float>();
    for (int r = 0; r < 3; ++r) {
      for (int q = 0; q < 3; ++q) row_.R[3 * r + q] = R(r, q);
      row_.c[r] = c[r];
    }
    row_.fx = static_cast<float>(k.fx_px), row_.fy = static_cast<float>(k.fy_px);
    row_.cx = static_cast<float>(k.cx_px), row_.cy = static_cast<float>(k.cy_px);
    // The views sample a copy with 8 spare bytes after the last pixel (the AVX2 form reads
    // 8 bytes from a pixel on).
    const auto row_bytes = 3 * static_cast<std::size_t>(bgr.cols);
    padded_.resize(row_bytes * static_cast<std::size_t>(bgr.rows) + 8);
    for (int v = 0; v < bgr.rows; ++v) {
      std::memcpy(padded_.data() + row_bytes * static_cast<std::size_t>(v), bgr.ptr(v), row_bytes);
    }
    img_ = detail::BlurImage{padded_.data(), row_bytes, bgr.cols, bgr.rows};
  }

  // Rows [v0, v1) of the blurred image into `light` (CV_32FC3 of the image's size).
  void rows(int v0, int v1, cv::Mat& light) const {
    const int cols = img_.width;
    thread_local std::vector<float> du, dv;  // a row's image motion over the exposure
    du.resize(static_cast<std::size_t>(cols));
    dv.resize(static_cast<std::size_t>(cols));
    for (int v = v0; v < v1; ++v) {
      const float y = (static_cast<float>(v) + 0.5f - row_.cy) / row_.fy;
      const float* z = depth_m_.ptr<float>(v);
#if THICKET_CAMERA_ROWS_AVX2
      if (detail::camera_rows_avx2()) {
        detail::image_motion_row_avx2(row_, z, cols, y, du.data(), dv.data());
        detail::blur_row_avx2(img_, du.data(), dv.data(), v, samples_, light.ptr<float>(v));
        continue;
      }
#endif
      detail::image_motion_row_scalar(row_, z, cols, y, du.data(), dv.data());
      detail::blur_row_scalar(img_, du.data(), dv.data(), v, samples_, light.ptr<float>(v));
    }
  }

 private:
  const cv::Mat& depth_m_;
  int samples_;
  detail::MotionRow row_{};
  std::vector<std::uint8_t> padded_;
  detail::BlurImage img_{};
};

// 1 at the centre down to 1 - loss in the corners, as cos^4 of the ray's angle falls
// (cos^2 = 1 / (1 + x^2 + y^2) on the normalised image plane): the factor of each pixel,
// repeated for B, G and R (CV_32FC3).
cv::Mat vignette_factors(const core::PinholeCamera& cam, double loss) {
  const core::PinholeIntrinsics& k = cam.intrinsics();
  auto cos4 = [&](double u, double v) {
    const double x = (u - k.cx_px) / k.fx_px, y = (v - k.cy_px) / k.fy_px;
    const double c2 = 1.0 / (1.0 + x * x + y * y);
    return c2 * c2;
  };
  const double corner = std::min(
      {cos4(0, 0), cos4(cam.width(), 0), cos4(0, cam.height()), cos4(cam.width(), cam.height())});
  const double scale = corner < 1 ? loss / (1 - corner) : 0.0;
  cv::Mat factors(cam.height(), cam.width(), CV_32FC3, cv::Scalar::all(1.0));
  std::vector<double> one_plus_x2(static_cast<std::size_t>(factors.cols));
  for (int u = 0; u < factors.cols; ++u) {
    const double x = (u + 0.5 - k.cx_px) / k.fx_px;
    one_plus_x2[static_cast<std::size_t>(u)] = 1.0 + x * x;
  }
  for (int v = 0; v < factors.rows; ++v) {
    const double y = (v + 0.5 - k.cy_px) / k.fy_px;
    float* row = factors.ptr<float>(v);
#if THICKET_CAMERA_ROWS_AVX2
    if (detail::camera_rows_avx2()) {
      detail::vignette_row_avx2(one_plus_x2.data(), y * y, scale, factors.cols, row);
      continue;
    }
#endif
    detail::vignette_row_scalar(one_plus_x2.data(), y * y, scale, factors.cols, row);
  }
  return factors;
}

// Vignetting in place on rows [v0, v1) of CV_32FC3: each value times its pixel's factor
// (1 times the factor is the factor, so the bits are those of multiplying the light in the
// row loops). The factors of the last camera and loss are kept per thread.
void vignette(cv::Mat& light, const core::PinholeCamera& cam, double loss, int v0, int v1) {
  struct Cache {
    core::PinholeIntrinsics k{};
    int width = 0, height = 0;
    double loss = -1;
    cv::Mat factors;
  };
  thread_local Cache cache;
  const core::PinholeIntrinsics& k = cam.intrinsics();
  if (cache.width != cam.width() || cache.height != cam.height() || cache.loss != loss ||
      cache.k.fx_px != k.fx_px || cache.k.fy_px != k.fy_px || cache.k.cx_px != k.cx_px ||
      cache.k.cy_px != k.cy_px) {
    cache = Cache{k, cam.width(), cam.height(), loss, vignette_factors(cam, loss)};
  }
  CV_Assert(light.size() == cache.factors.size());
  const auto n = 3 * static_cast<std::size_t>(light.cols);
  for (int v = v0; v < v1; ++v) {
    float* p = light.ptr<float>(v);
    const float* f = cache.factors.ptr<float>(v);
    for (std::size_t i = 0; i < n; ++i) p[i] *= f[i];
  }
}

}  // namespace

cv::Mat CameraProfile::apply(const cv::Mat& bgr, const cv::Mat& depth_m,
                             const core::PinholeCamera& camera, const CameraMotion& motion,
                             std::uint64_t seed) const {
  if (bgr.type() != CV_8UC3 || bgr.rows != camera.height() || bgr.cols != camera.width()) {
    throw core::InputError("camera profile: expected an 8-bit BGR image of the camera's size");
  }
  if (clean_) return bgr;
  const bool moving = motion.v_camera_m_s.norm() > 0 || motion.omega_camera_rad_s.norm() > 0;
  const bool blur = opts_.blur_samples > 1 && opts_.exposure_s > 0 && moving;
  if (blur && (depth_m.type() != CV_32FC1 || depth_m.size() != bgr.size())) {
    throw core::InputError("camera profile: motion blur needs the frame's depth (CV_32FC1)");
  }
  // The noise does not depend on the light: with two threads it is drawn beside the blur,
  // which goes in bands of rows to whichever thread is free.
  cv::Mat light(bgr.size(), CV_32FC3), noise(bgr.size(), CV_32FC3), grey(bgr.size(), CV_32FC1);
  std::optional<MotionBlur> blurred;
  if (blur) blurred.emplace(bgr, depth_m, camera, motion, opts_.exposure_s, opts_.blur_samples);
  constexpr int kBands = 4;
  core::opencv_pull(1 + kBands, [&](int part) {
    if (part == 0) {
      // cv::RNG(core::mix64(seed) | 1).fill(noise, cv::RNG::NORMAL, 0.0, 1.0), faster.
      core::fill_normal_as_cv_rng(core::mix64(seed) | 1, noise.ptr<float>(), noise.total() * 3);
      return;
    }
    const int v0 = (part - 1) * bgr.rows / kBands, v1 = part * bgr.rows / kBands;
    if (blurred) {
      blurred->rows(v0, v1, light);
    } else {
      bgr.rowRange(v0, v1).convertTo(light.rowRange(v0, v1), CV_32FC3);
    }
    if (opts_.vignetting > 0) vignette(light, camera, opts_.vignetting, v0, v1);
    cv::Mat grey_rows = grey.rowRange(v0, v1);
    cv::cvtColor(light.rowRange(v0, v1), grey_rows, cv::COLOR_BGR2GRAY);
  });
  const double gain = exposure_gain(cv::mean(grey)[0]);
  // Shot noise: sigma^2 = gain * signal / electrons_per_dn; read noise: gain * read_noise_dn.
  const auto read2 = static_cast<float>(std::pow(gain * opts_.read_noise_dn, 2.0));
  const auto shot = static_cast<float>(gain / opts_.electrons_per_dn);
  const auto g = static_cast<float>(gain);
  cv::Mat out(light.size(), CV_8UC3);
  core::opencv_pull(kBands, [&](int band) {
    const int n = 3 * light.cols;
    for (int v = band * light.rows / kBands; v < (band + 1) * light.rows / kBands; ++v) {
#if THICKET_CAMERA_ROWS_AVX2
      if (detail::camera_rows_avx2()) {
        detail::expose_row_avx2(light.ptr<float>(v), noise.ptr<float>(v), n, g, shot, read2,
                                out.ptr<std::uint8_t>(v));
        continue;
      }
#endif
      detail::expose_row_scalar(light.ptr<float>(v), noise.ptr<float>(v), n, g, shot, read2,
                                out.ptr<std::uint8_t>(v));
    }
  });
  return opts_.jpeg_quality > 0 ? core::jpeg_roundtrip(out, opts_.jpeg_quality) : out;
}

}  // namespace thicket::render
