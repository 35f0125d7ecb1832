#include "thicket/perception/hog_features.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, HogOptions& o) {
  s.add(p + ".bins", &o.bins, "", "unsigned orientation bins over 180 degrees").min(2).max(36);
  s.add(p + ".cells_per_side", &o.cells_per_side, "",
        "cells per region side (cell side patch_px / cells_per_side, at least half a patch)")
      .min(1)
      .max(2);
  s.add(p + ".norm_floor", &o.norm_floor, "grey/px",
        "regulariser of the L2 normalisation of a region's histograms")
      .min(0.0, true);
}

HogFeatures::HogFeatures(const HogOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.hog");
}

void HogFeatures::compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const {
  const cv::Mat& gray = frame.gray;
  if (gray.type() != CV_8UC1 || gray.cols != grid.width_px() || gray.rows != grid.height_px()) {
    throw core::InputError("hog features: grey image must be 8-bit and " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()) + " (the patch grid's size)");
  }
  const int k = opts_.cells_per_side;
  const int P = grid.patch_px();
  if (P % k != 0) {
    throw core::InputError("hog features: patch_px " + std::to_string(P) +
                           " is not a multiple of cells_per_side " + std::to_string(k));
  }
  const int cell = P / k;
  const int B = opts_.bins;
  const int ncx = grid.cols() * k, ncy = grid.rows() * k;

  // Per-thread scratch: buffers survive from frame to frame; compute stays reentrant.
  thread_local cv::Mat gx, gy, mag, ang;
  thread_local std::vector<float> cells;
  thread_local std::vector<double> integral;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 1, 0.5);  // ksize 1: [-1 0 1], no smoothing
  cv::Sobel(gray, gy, CV_32F, 0, 1, 1, 0.5);
  cv::cartToPolar(gx, gy, mag, ang, true);

  // Cell histograms: each pixel votes its magnitude into the two nearest bin centres.
  cells.assign(static_cast<std::size_t>(ncx) * ncy * B, 0.0f);
  const float bins_per_degree = B / 180.0f;
  for (int y = 0; y < gray.rows; ++y) {
    const float* m = mag.ptr<float>(y);
    const float* a = ang.ptr<float>(y);
    float* cell_row = cells.data() + static_cast<std::size_t>(y / cell) * ncx * B;
    for (int x = 0; x < gray.cols; ++x) {
      if (m[x] == 0.0f) continue;
      const float unsigned_deg = a[x] >= 180.0f ? a[x] - 180.0f : a[x];
      const float t = unsigned_deg * bins_per_degree;
      int b0 = static_cast<int>(t);
      const float frac = t - static_cast<float>(b0);
      if (b0 >= B) b0 -= B;
      const int b1 = b0 + 1 == B ? 0 : b0 + 1;
      float* h = cell_row + (x / cell) * B;
      h[b0] += m[x] * (1.0f - frac);
      h[b1] += m[x] * frac;
    }
  }
  // Integral over the cell grid: any block of cells sums in four look-ups per bin.
  const int iw = ncx + 1;
  integral.assign(static_cast<std::size_t>(ncy + 1) * iw * B, 0.0);
  for (int cy = 0; cy < ncy; ++cy) {
    std::vector<double> run(B, 0.0);
    for (int cx = 0; cx < ncx; ++cx) {
      const float* h = cells.data() + (static_cast<std::size_t>(cy) * ncx + cx) * B;
      const double* above = integral.data() + (static_cast<std::size_t>(cy) * iw + cx + 1) * B;
      double* here = integral.data() + (static_cast<std::size_t>(cy + 1) * iw + cx + 1) * B;
      for (int b = 0; b < B; ++b) {
        run[b] += h[b];
        here[b] = above[b] + run[b];
      }
    }
  }
  auto at = [&](int cx, int cy) {
    return integral.data() + (static_cast<std::size_t>(cy) * iw + cx) * B;
  };
  const float floor2 = static_cast<float>(opts_.norm_floor * opts_.norm_floor);
  // Descriptor of the block of cells [x0, x1) x [y0, y1) into o (region_dims values).
  auto describe_region = [&](int x0, int y0, int x1, int y1, float* o) {
    float norm2 = 0.0f;
    for (int j = 0; j < k; ++j) {
      const int sy0 = y0 + j * (y1 - y0) / k, sy1 = y0 + (j + 1) * (y1 - y0) / k;
      for (int i = 0; i < k; ++i) {
        const int sx0 = x0 + i * (x1 - x0) / k, sx1 = x0 + (i + 1) * (x1 - x0) / k;
        const double inv_px = 1.0 / (static_cast<double>(sx1 - sx0) * (sy1 - sy0) * cell * cell);
        const double *a = at(sx0, sy0), *b = at(sx1, sy0), *c = at(sx0, sy1), *d = at(sx1, sy1);
        float* v = o + (j * k + i) * B;
        for (int bin = 0; bin < B; ++bin) {
          v[bin] = static_cast<float>(std::max(0.0, d[bin] - b[bin] - c[bin] + a[bin]) * inv_px);
          norm2 += v[bin] * v[bin];
        }
      }
    }
    const float scale = 1.0f / std::sqrt(norm2 + floor2);
    for (int j = 0; j < region_dims(); ++j) o[j] *= scale;
  };

  const int d = region_dims();
  out.create(grid.patch_count(), dims(), CV_32F);
  std::vector<float> column(d), wide(d);
  for (int pc = 0; pc < grid.cols(); ++pc) {
    describe_region(pc * k, 0, (pc + 1) * k, ncy, column.data());
    const auto [c0, c1] = grid.wide_column_span(pc);
    describe_region(c0 * k, 0, c1 * k, ncy, wide.data());
    for (int pr = 0; pr < grid.rows(); ++pr) {
      float* o = out.ptr<float>(grid.index(pr, pc));
      describe_region(pc * k, pr * k, (pc + 1) * k, (pr + 1) * k, o);
      std::copy(column.begin(), column.end(), o + d);
      std::copy(wide.begin(), wide.end(), o + 2 * d);
    }
  }
}

}  // namespace thicket::perception
