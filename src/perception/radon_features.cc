#include "thicket/perception/radon_features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

const core::EnumNames<RadonSource>& enum_names(RadonSource) {
  static const core::EnumNames<RadonSource> names{{"gradient", RadonSource::kGradient},
                                                  {"intensity", RadonSource::kIntensity}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, RadonOptions& o) {
  s.add(p + ".angles", &o.angles, "", "projection angles, evenly spaced over 180 degrees")
      .min(1)
      .max(180);
  s.add_enum(p + ".source", &o.source, "projected map: Sobel gradient magnitude or grey intensity");
}

RadonFeatures::RadonFeatures(const RadonOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.radon");
}

double RadonFeatures::angle_deg(int k) const {
  return std::fmod(90.0 + 180.0 * k / opts_.angles, 180.0);
}

namespace {

// Longest chord of a w x h region along direction (c, s): the normaliser of a line sum.
float longest_chord(int w, int h, double c, double s) {
  const double inf = std::numeric_limits<double>::infinity();
  const double along_x = std::abs(c) > 1e-12 ? w / std::abs(c) : inf;
  const double along_y = std::abs(s) > 1e-12 ? h / std::abs(s) : inf;
  return static_cast<float>(std::min(along_x, along_y));
}

// The two largest values of v[0..n), largest first (0 where there are fewer).
void top_two(const float* v, int n, float& a, float& b) {
  a = 0.0f;
  b = 0.0f;
  bool have_a = false, have_b = false;
  for (int i = 0; i < n; ++i) {
    const float x = v[i];
    if (!have_a || x > a) {
      b = a;
      have_b = have_a;
      a = x;
      have_a = true;
    } else if (!have_b || x > b) {
      b = x;
      have_b = true;
    }
  }
}

}  // namespace

void RadonFeatures::compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const {
  const cv::Mat& gray = frame.gray;
  if (gray.type() != CV_8UC1 || gray.cols != grid.width_px() || gray.rows != grid.height_px()) {
    throw core::InputError("radon features: grey image must be 8-bit and " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()) + " (the patch grid's size)");
  }
  // Per-thread scratch: the maps keep their buffers from frame to frame (no page faults of
  // fresh large allocations in the frame loop), and compute stays safe to call concurrently.
  thread_local cv::Mat gx, gy, map;
  thread_local std::vector<float> bx, by, local, column_hist, wide_hist;
  if (opts_.source == RadonSource::kGradient) {
    // Scale 1/8: the Sobel kernel's central difference and [1 2 1] smoothing, in grey/px.
    cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
    cv::magnitude(gx, gy, map);
  } else {
    gray.convertTo(map, CV_32F);
  }

  const int n = opts_.angles;
  const int d = region_dims();
  const int W = grid.width_px(), H = grid.height_px(), P = grid.patch_px();
  out.create(grid.patch_count(), dims(), CV_32F);

  bx.resize(W);
  by.resize(H);
  for (int k = 0; k < n; ++k) {
    const double theta = std::numbers::pi * (0.5 + static_cast<double>(k) / n);
    double c = std::cos(theta), s = std::sin(theta);
    if (std::abs(c) < 1e-12) c = 0.0;
    if (std::abs(s) < 1e-12) s = 0.0;
    // Signed distance of pixel (X, Y) across the lines: rho = -X s + Y c. Shifted so that the
    // smallest rho in the image is 0.5 and truncated, a pixel goes to its nearest line. Float
    // sums of monotone terms are monotone, so a patch's extreme lines are at its corners.
    const double rho_min = std::min({0.0, -(W - 1) * s, (H - 1) * c, -(W - 1) * s + (H - 1) * c});
    for (int x = 0; x < W; ++x) bx[x] = static_cast<float>(-x * s);
    for (int y = 0; y < H; ++y) by[y] = static_cast<float>(y * c - rho_min + 0.5);
    auto line_of = [&](int x, int y) { return static_cast<int>(bx[x] + by[y]); };
    const int lines =
        std::max({line_of(0, 0), line_of(W - 1, 0), line_of(0, H - 1), line_of(W - 1, H - 1)}) + 1;
    column_hist.assign(static_cast<std::size_t>(grid.cols()) * lines, 0.0f);

    const float patch_norm = 1.0f / longest_chord(P, P, c, s);
    for (int pr = 0; pr < grid.rows(); ++pr) {
      for (int pc = 0; pc < grid.cols(); ++pc) {
        const int x0 = pc * P, y0 = pr * P;
        const int b0 = std::min({line_of(x0, y0), line_of(x0 + P - 1, y0), line_of(x0, y0 + P - 1),
                                 line_of(x0 + P - 1, y0 + P - 1)});
        const int b1 = std::max({line_of(x0, y0), line_of(x0 + P - 1, y0), line_of(x0, y0 + P - 1),
                                 line_of(x0 + P - 1, y0 + P - 1)});
        const int nb = b1 - b0 + 1;
        local.assign(nb, 0.0f);
        for (int y = y0; y < y0 + P; ++y) {
          const float* row = map.ptr<float>(y) + x0;
          const float* bxr = bx.data() + x0;
          const float t = by[y];
          float* hist = local.data();
          for (int x = 0; x < P; ++x) hist[static_cast<int>(bxr[x] + t) - b0] += row[x];
        }
        float a, b;
        top_two(local.data(), nb, a, b);
        float* o = out.ptr<float>(grid.index(pr, pc));
        o[2 * k] = a * patch_norm;
        o[2 * k + 1] = b * patch_norm;
        float* ch = column_hist.data() + static_cast<std::size_t>(pc) * lines + b0;
        for (int i = 0; i < nb; ++i) ch[i] += local[i];
      }
    }

    const float column_norm = 1.0f / longest_chord(P, H, c, s);
    for (int pc = 0; pc < grid.cols(); ++pc) {
      float a, b;
      top_two(column_hist.data() + static_cast<std::size_t>(pc) * lines, lines, a, b);
      for (int pr = 0; pr < grid.rows(); ++pr) {
        float* o = out.ptr<float>(grid.index(pr, pc)) + d;
        o[2 * k] = a * column_norm;
        o[2 * k + 1] = b * column_norm;
      }
      const auto [c0, c1] = grid.wide_column_span(pc);
      wide_hist.assign(lines, 0.0f);
      for (int cc = c0; cc < c1; ++cc) {
        const float* ch = column_hist.data() + static_cast<std::size_t>(cc) * lines;
        for (int i = 0; i < lines; ++i) wide_hist[i] += ch[i];
      }
      const float wide_norm = 1.0f / longest_chord((c1 - c0) * P, H, c, s);
      top_two(wide_hist.data(), lines, a, b);
      for (int pr = 0; pr < grid.rows(); ++pr) {
        float* o = out.ptr<float>(grid.index(pr, pc)) + 2 * d;
        o[2 * k] = a * wide_norm;
        o[2 * k + 1] = b * wide_norm;
      }
    }
  }
}

}  // namespace thicket::perception
