#include "thicket/render/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "thicket/core/image_io.h"
#include "thicket/core/random.h"
#include "thicket/render/noise.h"

namespace thicket::render {
namespace {

int next_pow2(int n) {
  int p = 1;
  while (p < n) p <<= 1;
  return p;
}

// Period of the modulation in metres: not a simple multiple of the texture's period.
constexpr double kModulationGsdM = 0.2913;
constexpr int kModulationSide = 256;

cv::Mat modulation_image(std::uint32_t seed) {
  cv::Mat img(kModulationSide, kModulationSide, CV_8UC3);
  for (int r = 0; r < kModulationSide; ++r) {
    for (int c = 0; c < kModulationSide; ++c) {
      const float n = 0.6f * value_noise2(c / 16.0f, r / 16.0f, seed + 21, kModulationSide / 16) +
                      0.4f * value_noise2(c / 4.0f, r / 4.0f, seed + 22, kModulationSide / 4);
      const auto v =
          static_cast<uchar>(std::clamp(255.0f * (0.55f + 0.45f * n) - 0.5f, 0.0f, 255.0f));
      img.at<cv::Vec3b>(r, c) = cv::Vec3b(v, v, v);
    }
  }
  return img;
}

}  // namespace

std::vector<GroundTexture::Level> GroundTexture::pyramid(cv::Mat image, double gsd_x,
                                                         double gsd_y) {
  std::vector<Level> levels;
  for (;;) {
    cv::Mat padded;
    cv::copyMakeBorder(image, padded, 0, 1, 0, 1, cv::BORDER_WRAP);
    levels.push_back({padded, static_cast<float>(1.0 / gsd_x), static_cast<float>(1.0 / gsd_y),
                      image.cols - 1, image.rows - 1, padded.data, padded.step[0]});
    if (image.cols <= 4 || image.rows <= 4) break;
    cv::Mat down;
    cv::resize(image, down, cv::Size(image.cols / 2, image.rows / 2), 0, 0, cv::INTER_AREA);
    image = down;
    gsd_x *= 2, gsd_y *= 2;
  }
  return levels;
}

namespace {

cv::Mat to_bgra(const cv::Mat& bgr) {
  cv::Mat bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  return bgra;
}

// Grey modulation as float, scaled so that albedo = texel * modulation.
cv::Mat to_scaled_grey(const cv::Mat& bgr) {
  cv::Mat grey, scaled;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(scaled, CV_32F, 1.25 / (255.0 * 255.0));
  return scaled;
}

}  // namespace

GroundTexture::GroundTexture(const cv::Mat& bgr, double gsd_x_m, double gsd_y_m, std::uint32_t seed,
                             bool modulate)
    : levels_(pyramid(to_bgra(bgr), gsd_x_m, gsd_y_m)),
      modulation_(modulate ? pyramid(to_scaled_grey(modulation_image(seed)), kModulationGsdM,
                                     kModulationGsdM)
                           : pyramid(cv::Mat(4, 4, CV_32F, cv::Scalar(1.0 / 255.0)),
                                     kModulationGsdM, kModulationGsdM)),
      base_gsd_m_(static_cast<float>(std::min(gsd_x_m, gsd_y_m))) {}

GroundTexture GroundTexture::procedural(const Illumination& light, std::uint32_t seed, int side,
                                        double gsd_m) {
  side = next_pow2(side);
  cv::Mat img(side, side, CV_8UC3);
  // Octaves of tileable value noise: patches of litter and soil.
  const int periods[] = {4, 16, 64, 256};
  const float weights[] = {0.45f, 0.25f, 0.18f, 0.12f};
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      float n = 0;
      for (int o = 0; o < 4; ++o) {
        const float s = static_cast<float>(periods[o]) / static_cast<float>(side);
        n += weights[o] * value_noise2(static_cast<float>(c) * s, static_cast<float>(r) * s,
                                       seed + static_cast<std::uint32_t>(o), periods[o]);
      }
      const float mix = std::clamp((n - 0.35f) * 2.5f, 0.0f, 1.0f);
      const Vec3 rgb = (light.ground_a_rgb * mix + light.ground_b_rgb * (1 - mix)) * 0.9;
      img.at<cv::Vec3b>(r, c) =
          cv::Vec3b(static_cast<uchar>(std::clamp(rgb[2] * 255.0, 0.0, 255.0)),
                    static_cast<uchar>(std::clamp(rgb[1] * 255.0, 0.0, 255.0)),
                    static_cast<uchar>(std::clamp(rgb[0] * 255.0, 0.0, 255.0)));
    }
  }
  // Fallen leaves and twigs: small randomly oriented ellipses and lines, wrapped at the edges.
  core::Rng rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const double px_per_m = 1.0 / gsd_m;
  const int leaves = static_cast<int>(side * side / (px_per_m * px_per_m) * 120);  // per m^2
  for (int i = 0; i < leaves; ++i) {
    const cv::Point2d c(u01(rng) * side, u01(rng) * side);
    const double len = (0.015 + 0.035 * u01(rng)) * px_per_m;
    const double angle = 180 * u01(rng);
    const double shade = 0.55 + 0.7 * u01(rng);
    const Vec3 base = u01(rng) < 0.7 ? light.ground_a_rgb : light.ground_b_rgb;
    const cv::Scalar color(std::min(255.0, base[2] * shade * 255),
                           std::min(255.0, base[1] * shade * 255),
                           std::min(255.0, base[0] * shade * 255));
    const bool twig = u01(rng) < 0.08;
    for (int dx : {-side, 0, side}) {
      for (int dy : {-side, 0, side}) {
        const cv::Point2d p = c + cv::Point2d(dx, dy);
        if (p.x < -2 * len || p.y < -2 * len || p.x > side + 2 * len || p.y > side + 2 * len)
          continue;
        const int shift = 4;  // sub-pixel precision
        const cv::Point pc(static_cast<int>(p.x * 16), static_cast<int>(p.y * 16));
        if (twig) {
          const double a = angle * core::kPi / 180;
          const cv::Point d(static_cast<int>(std::cos(a) * 2 * len * 16),
                            static_cast<int>(std::sin(a) * 2 * len * 16));
          cv::line(img, pc - d, pc + d, color * 0.6, 1, cv::LINE_AA, shift);
        } else {
          cv::ellipse(img, pc,
                      cv::Size(static_cast<int>(len * 16), static_cast<int>(len * 0.45 * 16)),
                      angle, 0, 360, color, cv::FILLED, cv::LINE_AA, shift);
        }
      }
    }
  }
  return GroundTexture(img, gsd_m, gsd_m, seed);
}

GroundTexture GroundTexture::from_image(const std::string& path, double gsd_m, std::uint32_t seed,
                                        bool modulate) {
  const cv::Mat img = core::read_color_image(path);
  const int w = std::min(next_pow2(img.cols), kMaxImageSidePx);
  const int h = std::min(next_pow2(img.rows), kMaxImageSidePx);
  cv::Mat resized;
  // Averaged where a side shrinks (a larger tile than the bound), interpolated where it grows.
  const bool shrinks = w < img.cols || h < img.rows;
  cv::resize(img, resized, cv::Size(w, h), 0, 0, shrinks ? cv::INTER_AREA : cv::INTER_CUBIC);
  return GroundTexture(resized, gsd_m * img.cols / w, gsd_m * img.rows / h, seed, modulate);
}

namespace {

// Level for a footprint, and the footprints [lo, hi) that choose it.
std::size_t level_for(double footprint_m, double gsd_m, std::size_t count, double& lo, double& hi) {
  double ratio = footprint_m / gsd_m;
  std::size_t level = 0;
  while (ratio >= 2 && level + 1 < count) ratio *= 0.5, ++level;
  lo = level == 0 ? 0.0 : gsd_m * static_cast<double>(1u << level);
  hi = level + 1 == count ? INFINITY : gsd_m * static_cast<double>(2u << level);
  return level;
}

}  // namespace

cv::Size GroundTexture::size_px() const {
  return {levels_.front().mask_x + 1, levels_.front().mask_y + 1};
}

GroundTexture::Sampler GroundTexture::sampler(double footprint_m) const {
  double lo_t, hi_t, lo_m, hi_m;
  const std::size_t t = level_for(footprint_m, base_gsd_m_, levels_.size(), lo_t, hi_t);
  const std::size_t m = level_for(footprint_m, kModulationGsdM, modulation_.size(), lo_m, hi_m);
  return {&levels_[t], &modulation_[m], std::max(lo_t, lo_m), std::min(hi_t, hi_m)};
}

Vec3 GroundTexture::albedo(double x_m, double y_m, double footprint_m) const {
  float bgr[3];
  albedo_bgr(sampler(footprint_m), static_cast<float>(x_m), static_cast<float>(y_m), bgr);
  return Vec3(bgr[2], bgr[1], bgr[0]);
}

}  // namespace thicket::render
