// Speed of one flow-odometry update on 320x240 downward frames (the paper runs its tracker at
// the camera's full rate), single-threaded (OpenCV's own threads off): pyramid of the new
// frame, Lucas-Kanade on the 8x8 grid, de-rotation, outlier rejection and the metric step.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "thicket/odometry/flow_odometry.h"

namespace {

using namespace thicket;

void BM_FlowOdometryUpdate(benchmark::State& state) {
  cv::setNumThreads(1);
  core::CameraOptions cam_opts;
  cam_opts.mount_xyz_m = {0.0, 0.0, -0.05};
  cam_opts.mount_pitch_deg = 90.0;
  const core::PinholeCamera camera(cam_opts);
  // Two views of a blurred random texture 2 px apart: updates alternate +2 and -2 px of flow.
  cv::Mat wide(240, 322, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(wide, wide, cv::Size(0, 0), 1.5);
  const cv::Mat frames[2] = {wide.colRange(0, 320).clone(), wide.colRange(2, 322).clone()};
  odometry::FlowOdometry odo({}, camera);
  double t = 0;
  long i = 0, ok = 0;
  for (auto _ : state) {
    t += 1.0 / 120;
    odo.add_imu({t, core::Vec3(0.01, -0.02, 0.1), core::Vec3(0, 0, 9.81)});
    odo.add_sonar({t, 1.55, true});
    const auto u = odo.add_frame(t, frames[i++ % 2]);
    if (u && u->quality == odometry::Quality::kOk) ++ok;
    benchmark::DoNotOptimize(u);
  }
  state.counters["ok_share"] = static_cast<double>(ok) / static_cast<double>(std::max(1L, i - 1));
  state.SetLabel("320x240 BGR, 8x8 grid, window 15, 2 levels");
}
BENCHMARK(BM_FlowOdometryUpdate)->Unit(benchmark::kMillisecond);

}  // namespace
