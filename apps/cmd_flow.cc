// thicket flow eval: the end-point error and the run time of the dense flow backend on a frame
// pair with ground-truth flow (MPI Sintel, TartanAir, Middlebury .flo).
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/flow_io.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/perception/flow_metrics.h"
#include "thicket/perception/optical_flow.h"

namespace thicket::app {
namespace fs = std::filesystem;

namespace {

cv::Mat read_grey(const std::string& path, const std::string& what) {
  if (!fs::is_regular_file(path)) throw core::InputError(path + ": no such file (" + what + ")");
  return core::read_image(path, core::ImageMode::kGrey);
}

std::string size_text(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

}  // namespace

void cmd_flow_eval(const Settings& s, const Common& c, const FlowEvalArgs& a) {
  refuse_output_over_inputs(
      c.out.empty() ? "metrics.json" : c.out,
      {{"--prev", a.prev}, {"--next", a.next}, {"--gt", a.gt}, {"--invalid", a.invalid}});
  perception::FlowOptions opts = s.features.flow;
  if (!a.method.empty()) {
    if (a.method != "farneback" && a.method != "dis") {
      throw core::InputError("--method " + a.method + ": expected farneback or dis");
    }
    opts.method = core::enum_from_name<perception::FlowMethod>(a.method, "--method");
  }
  const cv::Mat prev = read_grey(a.prev, "--prev");
  const cv::Mat next = read_grey(a.next, "--next");
  const cv::Mat gt = core::read_flo(a.gt);
  if (next.size() != prev.size()) {
    throw core::InputError(a.next + ": is " + size_text(next) + " but " + a.prev + " is " +
                           size_text(prev));
  }
  if (gt.size() != prev.size()) {
    throw core::InputError(a.gt + ": flow is " + size_text(gt) + " but " + a.prev + " is " +
                           size_text(prev));
  }
  cv::Mat invalid;
  if (!a.invalid.empty()) {
    invalid = read_grey(a.invalid, "--invalid");
    if (invalid.size() != gt.size()) {
      throw core::InputError(a.invalid + ": mask is " + size_text(invalid) + " but " + a.gt +
                             " is " + size_text(gt));
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const cv::Mat flow = perception::compute_flow(prev, next, opts);
  const auto stop = std::chrono::steady_clock::now();
  const double time_ms = std::chrono::duration<double, std::milli>(stop - start).count();

  const perception::FlowErrorStats e = perception::end_point_error(flow, gt, invalid);
  if (e.valid_px == 0) throw core::InputError(a.gt + ": no valid pixel to evaluate");
  const nlohmann::json j = {{"epe_px", e.epe_px},
                            {"time_ms", time_ms},
                            {"valid_px", e.valid_px},
                            {"method", core::enum_name(opts.method)}};
  const fs::path path = c.out.empty() ? fs::path("metrics.json") : fs::path(c.out);
  core::StagedOutput out(path.has_parent_path() ? path.parent_path() : fs::path("."));
  out.write(path.filename().string(), j.dump(2) + "\n");
  out.commit();
  std::ostringstream line;
  line << core::enum_name(opts.method) << ": end-point error " << std::fixed << std::setprecision(3)
       << e.epe_px << " px over " << e.valid_px << " pixels, " << std::setprecision(1) << time_ms
       << " ms; wrote " << path.string();
  say(c, line.str());
}

}  // namespace thicket::app
