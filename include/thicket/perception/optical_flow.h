// Dense optical flow between two grey frames: Farneback (Farneback, SCIA 2003, "Two-frame
// motion estimation based on polynomial expansion"), the paper's choice, or DIS (Kroeger et
// al., ECCV 2016, "Fast optical flow using dense inverse search") as a faster backend.
// Both are OpenCV's implementations.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "thicket/core/enum_names.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

// Names: farneback, dis.
enum class FlowMethod { kFarneback, kDis };
const core::EnumNames<FlowMethod>& enum_names(FlowMethod);
// OpenCV's DIS presets; names: ultrafast, fast, medium.
enum class DisPreset { kUltrafast, kFast, kMedium };
const core::EnumNames<DisPreset>& enum_names(DisPreset);

struct FlowOptions {
  FlowMethod method = FlowMethod::kFarneback;  // farneback or dis
  // Farneback parameters (OpenCV calcOpticalFlowFarneback).
  double pyr_scale = 0.5;                     // image scale between pyramid levels
  int levels = 3;                             // pyramid levels
  int window_px = 15;                         // averaging window
  int iterations = 3;                         // iterations per level
  int poly_n = 5;                             // pixel neighbourhood of the polynomial expansion
  double poly_sigma = 1.2;                    // Gaussian sigma of the polynomial expansion
  DisPreset dis_preset = DisPreset::kMedium;  // DIS: ultrafast, fast or medium
};

void describe(core::ConfigSchema& schema, const std::string& prefix, FlowOptions& opts);

// Forward flow from prev to next (CV_32FC2, pixels): next(x + u, y + v) ~ prev(x, y).
// Throws core::InputError for empty, non-8-bit-grey or differently sized images, and
// core::ConfigError for options that break their rules (keys perception.flow.*).
cv::Mat compute_flow(const cv::Mat& prev_gray, const cv::Mat& next_gray,
                     const FlowOptions& opts = {});

}  // namespace thicket::perception
