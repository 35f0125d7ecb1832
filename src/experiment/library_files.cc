#include "thicket/experiment/library_files.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

namespace {

// The overhead view: x (forward) up, y (left) to the left, 1 m grid.
cv::Mat draw_fan(const std::vector<planning::Trajectory>& candidates,
                 const planning::TrajectoryLibrary& lib) {
  double min_x = 0, max_x = 0, max_abs_y = 0.5;
  for (const auto& t : candidates) {
    for (const auto& q : t.samples) {
      min_x = std::min(min_x, q.p.x()), max_x = std::max(max_x, q.p.x());
      max_abs_y = std::max(max_abs_y, std::abs(q.p.y()));
    }
  }
  const double margin_m = 0.5;
  const double px_per_m = std::clamp(800.0 / (max_x - min_x + 2 * margin_m), 20.0, 200.0);
  const int width = static_cast<int>(std::ceil((2 * max_abs_y + 2 * margin_m) * px_per_m));
  const int height = static_cast<int>(std::ceil((max_x - min_x + 2 * margin_m) * px_per_m)) + 30;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto to_px = [&](const core::Vec3& p) {
    return cv::Point(static_cast<int>(std::lround(width / 2.0 - p.y() * px_per_m)),
                     static_cast<int>(std::lround((max_x + margin_m - p.x()) * px_per_m)) + 30);
  };
  for (int gx = static_cast<int>(std::floor(min_x - margin_m));
       gx <= static_cast<int>(std::ceil(max_x + margin_m)); ++gx) {
    cv::line(img, to_px({double(gx), max_abs_y + margin_m, 0}),
             to_px({double(gx), -max_abs_y - margin_m, 0}), cv::Scalar(235, 235, 235), 1);
  }
  for (int gy = -static_cast<int>(std::ceil(max_abs_y + margin_m));
       gy <= static_cast<int>(std::ceil(max_abs_y + margin_m)); ++gy) {
    cv::line(img, to_px({min_x - margin_m, double(gy), 0}),
             to_px({max_x + margin_m, double(gy), 0}), cv::Scalar(235, 235, 235), 1);
  }
  const auto polyline = [&](const planning::Trajectory& t, const cv::Scalar& colour, int thick) {
    std::vector<cv::Point> pts;
    for (const auto& q : t.samples) pts.push_back(to_px(q.p));
    cv::polylines(img, pts, false, colour, thick, cv::LINE_AA);
  };
  for (const auto& t : candidates) polyline(t, cv::Scalar(200, 200, 200), 1);
  for (std::size_t i = 1; i < lib.size(); ++i) polyline(lib[i], cv::Scalar(60, 160, 40), 1);
  if (lib.size() > 0) polyline(lib[0], cv::Scalar(20, 90, 10), 3);
  cv::circle(img, to_px(core::Vec3::Zero()), 4, cv::Scalar(0, 0, 200), cv::FILLED);
  std::ostringstream title;
  title << lib.size() << " of " << candidates.size() << " trajectories (green), grid 1 m";
  cv::putText(img, title.str(), {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  return img;
}

}  // namespace

int turn_rate_values_for(const std::string& candidates,
                         const planning::TrajectoryLibraryOptions& o) {
  long long n = 0;
  std::size_t used = 0;
  try {
    n = std::stoll(candidates, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const long long climbs = o.three_d ? std::max(1, o.climb_rate_values) : 1;
  if (used != candidates.size() || n < 1 || n % climbs != 0) {
    throw core::InputError("--candidates " + candidates +
                           ": expected a positive count of the form turn_rate_values^segments" +
                           (o.three_d ? " * climb_rate_values" : "") + " (e.g. 2401 = 7^4)");
  }
  const long long per_climb = n / climbs;
  const auto values = static_cast<long long>(
      std::llround(std::pow(static_cast<double>(per_climb), 1.0 / o.segments)));
  long long power = 1;
  for (int i = 0; i < o.segments; ++i) power *= values;
  if (power != per_climb) {
    throw core::InputError(
        "--candidates " + candidates + ": is not turn_rate_values^" + std::to_string(o.segments) +
        " (planning.library.segments = " + std::to_string(o.segments) + "), e.g. 2401 = 7^4");
  }
  return static_cast<int>(values);
}

LibraryFiles write_library_files(const planning::TrajectoryLibraryOptions& o,
                                 const fs::path& path) {
  if (path.filename().empty() || fs::is_directory(path)) {
    throw core::InputError("--out " + path.string() + ": expected a file name, e.g. library.yml");
  }
  const std::vector<planning::Trajectory> candidates = planning::roll_out_candidates(o);
  const planning::TrajectoryLibrary lib = planning::TrajectoryLibrary::build(o);

  const std::string stem = path.stem().string();
  core::StagedOutput out(path.has_parent_path() ? path.parent_path() : fs::path("."));
  lib.write_yaml(out.stage(path.filename().string()).string());
  core::write_image(out.stage(stem + ".png").string(), draw_fan(candidates, lib));
  std::ostringstream f;
  f << "pick,candidate,dispersion_m2\n" << std::setprecision(9);
  for (std::size_t i = 0; i < lib.size(); ++i) {
    f << i + 1 << "," << lib[i].candidate << "," << lib.dispersion()[i] << "\n";
  }
  out.write(stem + "_dispersion.csv", f.str());
  out.commit();
  return {lib.size(), candidates.size(), lib.dispersion().front(), lib.dispersion().back(),
          out.dir()};
}

}  // namespace thicket::experiment
