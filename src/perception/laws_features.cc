#include "thicket/perception/laws_features.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

const core::EnumNames<LawsColour>& enum_names(LawsColour) {
  static const core::EnumNames<LawsColour> names{{"bgr", LawsColour::kBgr},
                                                 {"lab", LawsColour::kLab}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, LawsOptions& o) {
  s.add(p + ".mean_window_px", &o.mean_window_px, "px",
        "side of the box window whose mean is removed before the masks (odd)")
      .min(1)
      .max(63);
  s.check(p + ".mean_window_px", "odd", [&o] { return o.mean_window_px % 2 == 1; });
  s.add_enum(p + ".colour", &o.colour, "colour space of the mean colour features");
}

namespace {

enum Vec { kL5 = 0, kE5 = 1, kS5 = 2, kR5 = 3 };

// Laws' 1-D vectors, each scaled to unit L1 norm.
const std::array<std::array<float, 5>, 4>& laws_vectors() {
  static const std::array<std::array<float, 5>, 4> v = {{
      {1 / 16.f, 4 / 16.f, 6 / 16.f, 4 / 16.f, 1 / 16.f},
      {-1 / 6.f, -2 / 6.f, 0.f, 2 / 6.f, 1 / 6.f},
      {-1 / 4.f, 0.f, 2 / 4.f, 0.f, -1 / 4.f},
      {1 / 16.f, -4 / 16.f, 6 / 16.f, -4 / 16.f, 1 / 16.f},
  }};
  return v;
}

// Masks in feature order: {vector down the columns (y), vector along the rows (x)}.
constexpr std::array<std::array<int, 2>, LawsFeatures::kMasks> kMaskVectors = {{
    {kL5, kE5},
    {kE5, kL5},
    {kL5, kS5},
    {kS5, kL5},
    {kE5, kE5},
    {kE5, kS5},
    {kS5, kE5},
    {kS5, kS5},
    {kR5, kR5},
}};

}  // namespace

const std::array<const char*, LawsFeatures::kMasks>& LawsFeatures::mask_names() {
  static const std::array<const char*, kMasks> names = {"L5E5", "E5L5", "L5S5", "S5L5", "E5E5",
                                                        "E5S5", "S5E5", "S5S5", "R5R5"};
  return names;
}

LawsFeatures::LawsFeatures(const LawsOptions& opts) : opts_(opts) {
  core::validate(opts_, "perception.laws");
}

void LawsFeatures::compute(const FeatureFrame& frame, const PatchGrid& grid, cv::Mat& out) const {
  const cv::Mat& gray = frame.gray;
  const cv::Mat& bgr = frame.bgr;
  if (gray.type() != CV_8UC1 || bgr.type() != CV_8UC3 || gray.size() != bgr.size() ||
      gray.cols != grid.width_px() || gray.rows != grid.height_px()) {
    throw core::InputError("laws features: images must be 8-bit grey and colour of " +
                           std::to_string(grid.width_px()) + "x" +
                           std::to_string(grid.height_px()) + " (the patch grid's size)");
  }
  // Per-thread scratch: buffers survive from frame to frame; compute stays reentrant.
  thread_local cv::Mat grey_f, local_mean, lab;
  thread_local std::array<cv::Mat, 4> along_x;
  thread_local std::array<cv::Mat, kMasks> response;
  thread_local std::vector<float> sums;

  gray.convertTo(grey_f, CV_32F);
  const cv::Size window(opts_.mean_window_px, opts_.mean_window_px);
  cv::boxFilter(grey_f, local_mean, CV_32F, window);
  cv::subtract(grey_f, local_mean, grey_f);

  const auto& vecs = laws_vectors();
  for (int v = 0; v < 4; ++v) {
    const cv::Mat kx(1, 5, CV_32F, const_cast<float*>(vecs[v].data()));
    cv::filter2D(grey_f, along_x[v], CV_32F, kx);
  }
  for (int m = 0; m < kMasks; ++m) {
    const cv::Mat ky(5, 1, CV_32F, const_cast<float*>(vecs[kMaskVectors[m][0]].data()));
    cv::filter2D(along_x[kMaskVectors[m][1]], response[m], CV_32F, ky);
  }
  const cv::Mat* colour = &bgr;
  if (opts_.colour == LawsColour::kLab) {
    cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
    colour = &lab;
  }

  const int k = region_dims();
  const int P = grid.patch_px();
  sums.assign(static_cast<std::size_t>(grid.patch_count()) * k, 0.0f);
  for (int y = 0; y < gray.rows; ++y) {
    float* row_sums = sums.data() + static_cast<std::size_t>(grid.index(y / P, 0)) * k;
    for (int m = 0; m < kMasks; ++m) {
      const float* r = response[m].ptr<float>(y);
      for (int pc = 0; pc < grid.cols(); ++pc) {
        float acc = 0.0f;
        for (int x = pc * P; x < (pc + 1) * P; ++x) acc += std::abs(r[x]);
        row_sums[pc * k + m] += acc;
      }
    }
    const uchar* c = colour->ptr<uchar>(y);
    for (int pc = 0; pc < grid.cols(); ++pc) {
      int acc[3] = {0, 0, 0};
      for (int x = pc * P; x < (pc + 1) * P; ++x) {
        acc[0] += c[3 * x];
        acc[1] += c[3 * x + 1];
        acc[2] += c[3 * x + 2];
      }
      for (int ch = 0; ch < 3; ++ch) row_sums[pc * k + kMasks + ch] += static_cast<float>(acc[ch]);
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
