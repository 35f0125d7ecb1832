#include "thicket/perception/optical_flow.h"

#include <opencv2/video/tracking.hpp>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

const core::EnumNames<FlowMethod>& enum_names(FlowMethod) {
  static const core::EnumNames<FlowMethod> names{{"farneback", FlowMethod::kFarneback},
                                                 {"dis", FlowMethod::kDis}};
  return names;
}

const core::EnumNames<DisPreset>& enum_names(DisPreset) {
  static const core::EnumNames<DisPreset> names{{"ultrafast", DisPreset::kUltrafast},
                                                {"fast", DisPreset::kFast},
                                                {"medium", DisPreset::kMedium}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, FlowOptions& o) {
  s.add_enum(p + ".method", &o.method, "dense flow backend");
  s.add(p + ".pyr_scale", &o.pyr_scale, "", "Farneback: scale between pyramid levels")
      .min(0.1)
      .max(0.9);
  s.add(p + ".levels", &o.levels, "", "Farneback: pyramid levels").min(1).max(8);
  s.add(p + ".window_px", &o.window_px, "px", "Farneback: averaging window").min(3).max(101);
  s.add(p + ".iterations", &o.iterations, "", "Farneback: iterations per level").min(1).max(20);
  s.add(p + ".poly_n", &o.poly_n, "px", "Farneback: polynomial expansion neighbourhood")
      .min(5)
      .max(7);
  s.check(p + ".poly_n", "5 or 7", [&o] { return o.poly_n == 5 || o.poly_n == 7; });
  s.add(p + ".poly_sigma", &o.poly_sigma, "px", "Farneback: polynomial expansion sigma")
      .min(0.5)
      .max(3.0);
  s.add_enum(p + ".dis_preset", &o.dis_preset, "DIS: speed preset");
}

cv::Mat compute_flow(const cv::Mat& prev_gray, const cv::Mat& next_gray, const FlowOptions& o) {
  core::validate(o, "perception.flow");
  if (prev_gray.empty() || next_gray.empty()) throw core::InputError("flow: an image is empty");
  if (prev_gray.type() != CV_8UC1 || next_gray.type() != CV_8UC1) {
    throw core::InputError("flow: images must be 8-bit grey");
  }
  if (prev_gray.size() != next_gray.size()) {
    throw core::InputError("flow: the two images differ in size");
  }
  cv::Mat flow;
  if (o.method == FlowMethod::kFarneback) {
    cv::calcOpticalFlowFarneback(prev_gray, next_gray, flow, o.pyr_scale, o.levels, o.window_px,
                                 o.iterations, o.poly_n, o.poly_sigma, 0);
  } else {
    const int preset = o.dis_preset == DisPreset::kUltrafast ? cv::DISOpticalFlow::PRESET_ULTRAFAST
                       : o.dis_preset == DisPreset::kFast    ? cv::DISOpticalFlow::PRESET_FAST
                                                             : cv::DISOpticalFlow::PRESET_MEDIUM;
    cv::Ptr<cv::DISOpticalFlow> dis = cv::DISOpticalFlow::create(preset);
    dis->calc(prev_gray, next_gray, flow);
  }
  return flow;
}

}  // namespace thicket::perception
