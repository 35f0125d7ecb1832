// Speed of one flow-odometry update on 320x240 downward frames (the paper runs its tracker at
// the camera's full rate), single-threaded (OpenCV's own threads off): pyramid of the new
// frame, Lucas-Kanade on the 8x8 grid, de-rotation, outlier rejection and the metric step.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/odometry/flow_odometry.h"

namespace {

using namespace thicket;

void BM_FlowOdometryUpdate(benchmark::State& state) {
  cv::setNumThreads(1);
  core::CameraOptions cam_opts;
  cam_opts.mount_xyz_m = {0.0, 0.0, -0.05};
  cam_opts.mount_pitch_deg = 90.0;
  const core::PinholeCamera camera(cam_opts);
  // A steady flight: 240 views of a blurred random texture moving 2.3 px right and 0.7 px
  // down per frame (2 m/s at 1.5 m and 120 Hz); tracking restarts when the sequence wraps.
  cv::Mat ground(240 + 200, 320 + 600, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(ground, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(ground, ground, cv::Size(0, 0), 1.5);
  std::vector<cv::Mat> frames(240);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -2.3 * k, 0, 1, -0.7 * k);
    cv::warpAffine(ground, frames[k], shift, cv::Size(320, 240), cv::INTER_LINEAR);
  }
  odometry::FlowOdometry odo({}, camera);
  double t = 0;
  long i = 0, ok = 0, updates = 0;
  for (auto _ : state) {
    const std::size_t k = static_cast<std::size_t>(i++) % frames.size();
    if (k == 0) odo.reset_tracking();
    t += 1.0 / 120;
    odo.add_imu({t, core::Vec3::Zero(), core::Vec3(0, 0, 9.81)});
    odo.add_sonar({t, 1.55, true});
    const auto u = odo.add_frame(t, frames[k]);
    if (u) ++updates;
    if (u && u->quality == odometry::Quality::kOk) ++ok;
    benchmark::DoNotOptimize(u);
  }
  state.counters["ok_share"] = static_cast<double>(ok) / static_cast<double>(std::max(1L, updates));
  state.SetLabel("320x240 BGR, 8x8 grid, window 15, 2 levels");
}
BENCHMARK(BM_FlowOdometryUpdate)->Unit(benchmark::kMillisecond);

}  // namespace
