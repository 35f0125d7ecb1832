#include "thicket/render/ground_texture.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "thicket/core/image_io.h"
#include "thicket/render/noise.h"

namespace thicket::render {

GroundTexture::GroundTexture(cv::Mat level0, double gsd_m) : gsd_m_(gsd_m) {
  levels_.push_back(level0);
  while (levels_.back().cols > 4 && levels_.back().rows > 4) {
    cv::Mat down;
    cv::resize(levels_.back(), down, cv::Size(levels_.back().cols / 2, levels_.back().rows / 2), 0,
               0, cv::INTER_AREA);
    levels_.push_back(down);
  }
}

GroundTexture GroundTexture::procedural(const Illumination& light, std::uint32_t seed, int side,
                                        double gsd_m) {
  cv::Mat img(side, side, CV_8UC3);
  // Octaves of tileable value noise: large patches of litter and soil, then leaves and twigs.
  const int periods[] = {4, 16, 64, 256};
  const float weights[] = {0.45f, 0.25f, 0.18f, 0.12f};
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      float n = 0, leaf = 0;
      for (int o = 0; o < 4; ++o) {
        const float s = static_cast<float>(periods[o]) / static_cast<float>(side);
        n += weights[o] * value_noise2(static_cast<float>(c) * s, static_cast<float>(r) * s,
                                       seed + static_cast<std::uint32_t>(o), periods[o]);
      }
      leaf = value_noise2(static_cast<float>(c) * 0.25f, static_cast<float>(r) * 0.25f, seed + 9,
                          side / 4);
      const float mix = std::clamp((n - 0.35f) * 2.5f, 0.0f, 1.0f);
      Vec3 rgb = light.ground_a_rgb * mix + light.ground_b_rgb * (1 - mix);
      rgb *= 0.75 + 0.5 * leaf;
      auto& px = img.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) {
        px[2 - k] = static_cast<uchar>(std::clamp(rgb[k] * 255.0, 0.0, 255.0));
      }
    }
  }
  return GroundTexture(img, gsd_m);
}

GroundTexture GroundTexture::from_image(const std::string& path, double gsd_m) {
  return GroundTexture(core::read_color_image(path), gsd_m);
}

Vec3 GroundTexture::albedo(double x_m, double y_m, double footprint_m) const {
  // Level whose texel matches the footprint.
  double ratio = footprint_m / gsd_m_;
  std::size_t level = 0;
  while (ratio >= 2 && level + 1 < levels_.size()) ratio *= 0.5, ++level;
  const cv::Mat& img = levels_[level];
  const double scale = 1.0 / (gsd_m_ * static_cast<double>(1u << level));
  // Texture u along world x, v along world -y (an image seen from above, north up).
  const double u = x_m * scale - 0.5, v = -y_m * scale - 0.5;
  // Wrap into [0, size) without integer division.
  const double uw = u - img.cols * std::floor(u / img.cols), vw = v - img.rows * std::floor(v / img.rows);
  const double fu = std::floor(uw), fv = std::floor(vw);
  const float tu = static_cast<float>(uw - fu), tv = static_cast<float>(vw - fv);
  const int c0 = std::min(static_cast<int>(fu), img.cols - 1), c1 = c0 + 1 == img.cols ? 0 : c0 + 1;
  const int r0 = std::min(static_cast<int>(fv), img.rows - 1), r1 = r0 + 1 == img.rows ? 0 : r0 + 1;
  const cv::Vec3b& a = img.at<cv::Vec3b>(r0, c0);
  const cv::Vec3b& b = img.at<cv::Vec3b>(r0, c1);
  const cv::Vec3b& c = img.at<cv::Vec3b>(r1, c0);
  const cv::Vec3b& d = img.at<cv::Vec3b>(r1, c1);
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    const float top = a[k] + (b[k] - a[k]) * tu, bottom = c[k] + (d[k] - c[k]) * tu;
    out[2 - k] = (top + (bottom - top) * tv) * (1.0 / 255.0);
  }
  return out;
}

}  // namespace thicket::render
