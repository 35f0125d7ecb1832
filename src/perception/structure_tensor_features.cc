#include "thicket/perception/structure_tensor_features.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, StructureTensorOptions& o) {
  s.add(p + ".window_px", &o.window_px, "px", "side of the box window smoothing the tensor (odd)")
      .min(1)
      .max(31);
  s.check(p + ".window_px", "odd", [&o] { return o.window_px % 2 == 1; });
  s.add(p + ".orientation_bins", &o.orientation_bins, "",
        "orientation histogram bins over 180 degrees (bin 0 centred on horizontal gradients)")
      .min(2)
      .max(36);
  s.add(p + ".min_trace", &o.min_trace, "(grey/px)^2",
        "tensor trace below which a pixel counts as without structure")
      .min(0.0);
}

StructureTensorFeatures::StructureTensorFeatures(const StructureTensorOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.structure_tensor");
}

void StructureTensorFeatures::compute(const FeatureFrame& frame, const PatchGrid& grid,
                                      cv::Mat& out) const {
  const cv::Mat& gray = frame.gray;
  if (gray.type() != CV_8UC1 || gray.cols != grid.width_px() || gray.rows != grid.height_px()) {
    throw core::InputError("structure tensor features: grey image must be 8-bit and " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()) + " (the patch grid's size)");
  }
  // Per-thread scratch: buffers survive from frame to frame; compute stays reentrant.
  thread_local cv::Mat gx, gy, prod, jxx, jxy, jyy, diff, twice_xy, angle;
  thread_local std::vector<float> sums;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  const cv::Size window(opts_.window_px, opts_.window_px);
  cv::multiply(gx, gx, prod);
  cv::boxFilter(prod, jxx, CV_32F, window);
  cv::multiply(gx, gy, prod);
  cv::boxFilter(prod, jxy, CV_32F, window);
  cv::multiply(gy, gy, prod);
  cv::boxFilter(prod, jyy, CV_32F, window);
  // Twice the dominant gradient angle: atan2(2 Jxy, Jxx - Jyy), in degrees [0, 360).
  cv::subtract(jxx, jyy, diff);
  cv::multiply(jxy, cv::Scalar::all(2.0), twice_xy);
  cv::phase(diff, twice_xy, angle, true);

  const int bins = opts_.orientation_bins;
  const int k = region_dims();
  const int P = grid.patch_px();
  const float min_trace = static_cast<float>(opts_.min_trace);
  const float bins_per_degree2 = bins / 360.0f;  // bins per degree of the doubled angle
  sums.assign(static_cast<std::size_t>(grid.patch_count()) * k, 0.0f);
  for (int y = 0; y < gray.rows; ++y) {
    const float* a = jxx.ptr<float>(y);
    const float* c = jyy.ptr<float>(y);
    const float* d = diff.ptr<float>(y);
    const float* e = twice_xy.ptr<float>(y);
    const float* ang = angle.ptr<float>(y);
    float* row_sums = sums.data() + static_cast<std::size_t>(grid.index(y / P, 0)) * k;
    for (int x = 0; x < gray.cols; ++x) {
      float* s = row_sums + (x / P) * k;
      const float trace = a[x] + c[x];
      const float r = std::sqrt(d[x] * d[x] + e[x] * e[x]);  // l1 - l2
      s[bins] += 0.5f * (trace + r);
      s[bins + 1] += std::max(0.0f, 0.5f * (trace - r));
      if (trace >= min_trace && trace > 0.0f) {
        const float coherence = std::min(1.0f, r / trace);
        int b = static_cast<int>(ang[x] * bins_per_degree2 + 0.5f);
        if (b >= bins) b -= bins;
        s[b] += coherence;
        s[bins + 2] += coherence;
      }
    }
  }
  cv::Mat per_patch(grid.patch_count(), k, CV_32F);
  const float inv_area = 1.0f / static_cast<float>(P * P);
  for (int p = 0; p < grid.patch_count(); ++p) {
    float* o = per_patch.ptr<float>(p);
    const float* s = sums.data() + static_cast<std::size_t>(p) * k;
    for (int j = 0; j < k; ++j) o[j] = s[j] * inv_area;
  }
  // copyTo writes into a caller's block of a wider matrix in place when it has the right size.
  pool_over_regions(per_patch, grid, std::vector<Pool>(k, Pool::kMean)).copyTo(out);
}

}  // namespace thicket::perception
