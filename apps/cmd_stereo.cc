// thicket stereo: SGBM disparity and depth of a rectified pair; thicket stereo eval: the
// Middlebury measures of a disparity against ground truth.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/perception/stereo.h"

namespace thicket::app {
namespace fs = std::filesystem;

namespace {

// The depth at which the colour map saturates: the 98th percentile of the finite depths.
double colour_range_m(const cv::Mat& depth_m) {
  std::vector<float> finite;
  finite.reserve(depth_m.total());
  for (int y = 0; y < depth_m.rows; ++y) {
    const float* d = depth_m.ptr<float>(y);
    for (int x = 0; x < depth_m.cols; ++x) {
      if (std::isfinite(d[x])) finite.push_back(d[x]);
    }
  }
  if (finite.empty()) return 1.0;
  const auto k = static_cast<std::ptrdiff_t>(0.98 * static_cast<double>(finite.size() - 1));
  std::nth_element(finite.begin(), finite.begin() + k, finite.end());
  return std::max(1e-3, static_cast<double>(finite[static_cast<std::size_t>(k)]));
}

}  // namespace

void cmd_stereo(const Settings& s, const Common& c, const StereoArgs& a) {
  if (a.left.empty() || a.right.empty() || a.calib.empty()) {
    throw core::InputError(
        "stereo: --left, --right and --calib are required (or use `thicket stereo eval`)");
  }
  refuse_output_over_inputs(c.out.empty() ? "stereo" : c.out,
                            {{"--left", a.left}, {"--right", a.right}, {"--calib", a.calib}});
  const perception::MiddleburyCalib calib = perception::read_middlebury_calib(a.calib);
  const cv::Mat left = core::read_color_image(a.left);
  const cv::Mat right = core::read_color_image(a.right);
  if (left.size() != right.size()) {
    throw core::InputError(a.right + ": is " + std::to_string(right.cols) + "x" +
                           std::to_string(right.rows) + " but " + a.left + " is " +
                           std::to_string(left.cols) + "x" + std::to_string(left.rows));
  }
  if (left.cols != calib.width_px || left.rows != calib.height_px) {
    throw core::InputError(a.left + ": is " + std::to_string(left.cols) + "x" +
                           std::to_string(left.rows) + " but " + a.calib + " says " +
                           std::to_string(calib.width_px) + "x" + std::to_string(calib.height_px));
  }
  perception::StereoOptions opts = s.stereo;
  opts.num_disparities = perception::disparity_range(s.stereo, &calib);
  const cv::Mat disparity = perception::compute_disparity(left, right, opts);
  const cv::Mat depth =
      perception::disparity_to_depth(disparity, calib.f_px, calib.baseline_m, calib.doffs_px);

  core::StagedFolder out(c.out.empty() ? fs::path("stereo") : fs::path(c.out), "disparity.pfm");
  core::write_pfm(out.stage("disparity.pfm").string(), disparity);
  core::write_pfm(out.stage("depth.pfm").string(), depth);
  core::write_image(out.stage("depth.png").string(),
                    core::colorize_depth(depth, colour_range_m(depth)));
  out.commit();
  const double valid = static_cast<double>(cv::countNonZero(disparity < 1e30f)) /
                       static_cast<double>(disparity.total());
  std::ostringstream line;
  line << "wrote " << out.target().string()
       << "/{disparity.pfm,depth.pfm,depth.png}: " << opts.num_disparities << " disparities, "
       << std::fixed << std::setprecision(1) << 100.0 * valid << " % of pixels with a disparity";
  say(c, line.str());
}

void cmd_stereo_eval(const Common& c, const std::string& disparity_path,
                     const std::string& gt_path) {
  refuse_output_over_inputs(c.out.empty() ? "metrics.json" : c.out,
                            {{"--disparity", disparity_path}, {"--gt", gt_path}});
  const cv::Mat disparity = core::read_pfm(disparity_path);
  const cv::Mat gt = core::read_pfm(gt_path);
  if (disparity.size() != gt.size()) {
    throw core::InputError(disparity_path + ": is " + std::to_string(disparity.cols) + "x" +
                           std::to_string(disparity.rows) + " but " + gt_path + " is " +
                           std::to_string(gt.cols) + "x" + std::to_string(gt.rows));
  }
  const perception::StereoMetrics m = perception::evaluate_disparity(disparity, gt);
  if (m.gt_px == 0) throw core::InputError(gt_path + ": has no pixel with a known disparity");
  const nlohmann::json j = {{"bad_2_pct", m.bad_2_pct},
                            {"avg_err_px", m.avg_err_px},
                            {"density", m.density},
                            {"gt_px", m.gt_px},
                            {"evaluated_px", m.evaluated_px}};
  const fs::path path = c.out.empty() ? fs::path("metrics.json") : fs::path(c.out);
  core::StagedOutput out(path.has_parent_path() ? path.parent_path() : fs::path("."));
  out.write(path.filename().string(), j.dump(2) + "\n");
  out.commit();
  std::ostringstream line;
  line << std::fixed << std::setprecision(2) << "density " << 100.0 * m.density << " %, bad 2 px "
       << m.bad_2_pct << " %, mean error " << std::setprecision(3) << m.avg_err_px << " px; wrote "
       << path.string();
  say(c, line.str());
}

}  // namespace thicket::app
