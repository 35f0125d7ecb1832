#include "thicket/perception/patch_grid.h"

#include <algorithm>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, PatchGridOptions& o) {
  s.add(p + ".patch_px", &o.patch_px, "px", "side of a square patch (divides the image size)")
      .min(4)
      .max(256);
}

PatchGrid::PatchGrid(int width_px, int height_px, const PatchGridOptions& opts)
    : width_px_(width_px), height_px_(height_px), patch_px_(opts.patch_px) {
  core::validate(opts, "perception.patch_grid");
  if (patch_px_ <= 0 || width_px <= 0 || height_px <= 0 || width_px % patch_px_ != 0 ||
      height_px % patch_px_ != 0) {
    throw core::InputError("patch grid: image " + std::to_string(width_px) + "x" +
                           std::to_string(height_px) + " is not a multiple of patch_px " +
                           std::to_string(patch_px_));
  }
  cols_ = width_px / patch_px_;
  rows_ = height_px / patch_px_;
}

cv::Rect PatchGrid::patch_rect(int index) const {
  return {col_of(index) * patch_px_, row_of(index) * patch_px_, patch_px_, patch_px_};
}

cv::Rect PatchGrid::column_rect(int col) const {
  return {col * patch_px_, 0, patch_px_, height_px_};
}

std::pair<int, int> PatchGrid::wide_column_span(int col) const {
  return {std::max(0, col - 1), std::min(cols_, col + 2)};
}

cv::Rect PatchGrid::wide_column_rect(int col) const {
  const auto [c0, c1] = wide_column_span(col);
  return {c0 * patch_px_, 0, (c1 - c0) * patch_px_, height_px_};
}

std::array<cv::Rect, kRegionCount> PatchGrid::regions(int index) const {
  const int col = col_of(index);
  return {patch_rect(index), column_rect(col), wide_column_rect(col)};
}

}  // namespace thicket::perception
