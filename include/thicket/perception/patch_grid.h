// The patch grid of the monocular depth predictor (Dey, Shankar, Zeng et al., "Vision and
// Learning for Deliberative Monocular Cluttered Flight", sec. "Monocular Depth Prediction"):
// non-overlapping square patches; each patch is described on three regions: the patch, the
// full-height column of the patch's width and the full-height column three patches wide
// centred on it (clipped at the image border).
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct PatchGridOptions {
  int patch_px = 16;  // side of a square patch; the image size must be a multiple of it
};

void describe(core::ConfigSchema& schema, const std::string& prefix, PatchGridOptions& opts);

enum class Region { kPatch = 0, kColumn = 1, kWideColumn = 2 };
inline constexpr int kRegionCount = 3;

class PatchGrid {
 public:
  // Throws core::InputError when the image size is not a positive multiple of patch_px.
  PatchGrid(int width_px, int height_px, const PatchGridOptions& opts = {});

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  int patch_px() const { return patch_px_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  int patch_count() const { return cols_ * rows_; }
  // Patches are numbered row-major: index = row * cols() + col.
  int index(int row, int col) const { return row * cols_ + col; }
  int row_of(int index) const { return index / cols_; }
  int col_of(int index) const { return index % cols_; }

  cv::Rect patch_rect(int index) const;
  cv::Rect column_rect(int col) const;       // full height, one patch wide
  cv::Rect wide_column_rect(int col) const;  // full height, cols col-1..col+1 clipped
  // The three regions of a patch, in Region order.
  std::array<cv::Rect, kRegionCount> regions(int index) const;
  // First and one-past-last patch column of the wide column of `col`.
  std::pair<int, int> wide_column_span(int col) const;

 private:
  int width_px_, height_px_, patch_px_, cols_, rows_;
};

}  // namespace thicket::perception
