// Speed of one flow-odometry update on 320x240 downward frames (the paper runs its tracker at
// the camera's full rate), single-threaded (OpenCV's own threads off): pyramid of the new
// frame, the features chosen in it, Lucas-Kanade on them, de-rotation, outlier rejection and
// the metric step; and of the same update when the whole image is aligned instead.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "thicket/odometry/flow_odometry.h"

namespace {

using namespace thicket;

// A steady flight: 240 views of a blurred random texture moving 2.3 px right and 0.7 px
// down per frame (2 m/s at 1.5 m and 120 Hz); tracking restarts when the sequence wraps.
void fly(benchmark::State& state, const odometry::FlowOdometryOptions& opts, double blur_px,
         odometry::Quality expected) {
  cv::setNumThreads(1);
  core::CameraOptions cam_opts;
  cam_opts.mount_xyz_m = {0.0, 0.0, -0.05};
  cam_opts.mount_pitch_deg = 90.0;
  const core::PinholeCamera camera(cam_opts);
  cv::Mat ground(240 + 200, 320 + 600, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(ground, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(ground, ground, cv::Size(0, 0), blur_px);
  std::vector<cv::Mat> frames(240);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -2.3 * k, 0, 1, -0.7 * k);
    cv::warpAffine(ground, frames[k], shift, cv::Size(320, 240), cv::INTER_LINEAR);
  }
  odometry::FlowOdometry odo(opts, camera);
  double t = 0;
  long i = 0, as_expected = 0, updates = 0;
  for (auto _ : state) {
    const std::size_t k = static_cast<std::size_t>(i++) % frames.size();
    if (k == 0) odo.reset_tracking();
    t += 1.0 / 120;
    odo.add_imu({t, core::Vec3::Zero(), core::Vec3(0, 0, 9.81)});
    odo.add_sonar({t, 1.55, true});
    const auto u = odo.add_frame(t, frames[k]);
    if (u) ++updates;
    if (u && u->quality == expected) ++as_expected;
    benchmark::DoNotOptimize(u);
  }
  state.counters["share"] =
      static_cast<double>(as_expected) / static_cast<double>(std::max(1L, updates));
}

void BM_FlowOdometryUpdate(benchmark::State& state) {
  fly(state, {}, 1.5, odometry::Quality::kOk);
  state.SetLabel("320x240 BGR, 8x8 cells, window 15, 2 levels; share: ok");
}
BENCHMARK(BM_FlowOdometryUpdate)->Unit(benchmark::kMillisecond);

// The fallback's cost: the features are made to fail (odometry.flow.min_tracked above the
// cells), so every update aligns the whole image (one Lucas-Kanade window of 169x169 px).
void BM_FlowOdometryWholeImage(benchmark::State& state) {
  odometry::FlowOdometryOptions opts;
  opts.min_tracked = 4096;
  fly(state, opts, 4.0, odometry::Quality::kWholeImage);
  state.SetLabel("320x240 BGR, texture blurred 4 px; share: whole_image");
}
BENCHMARK(BM_FlowOdometryWholeImage)->Unit(benchmark::kMillisecond);

}  // namespace
