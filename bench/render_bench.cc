// Rendering speed at the paper's high clutter (one tree per 36 m^2), single-threaded.
// Targets (issue 2): front 320x240 colour + depth + classes <= 6.7 ms, downward <= 1 ms.
#include <benchmark/benchmark.h>

#include "thicket/core/mwc_normal.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/random.h"
#include "thicket/render/renderer.h"
#include "thicket/world/world_file.h"

namespace {

using namespace thicket;

const world::Forest& bench_forest() {
  static const world::Forest forest = [] {
    world::WorldSpec spec;
    spec.seed = 3;
    spec.extent = {-80, -80, 80, 80};
    spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, 3).stems_in(spec.extent);
    return world::build_forest(spec);
  }();
  return forest;
}

// Poses along a straight line through the forest, lifted out of trunks.
core::Pose pose_at(int i) {
  const double x = -20 + 0.37 * (i % 100);
  return core::pose_from_xyz_ypr({x, 0.11 * (i % 7), 1.5}, 0.05 * (i % 11), 0, 0);
}

void run(benchmark::State& state, const core::CameraOptions& cam_opts) {
  const world::Forest& forest = bench_forest();
  const render::Renderer renderer{render::RenderOptions{}};
  const core::PinholeCamera cam(cam_opts);
  int i = 0;
  for (auto _ : state) {
    auto frame = renderer.render(forest, cam, pose_at(i++) * cam.T_body_camera());
    benchmark::DoNotOptimize(frame.bgr.data);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderFront(benchmark::State& state) { run(state, core::CameraOptions{}); }

void BM_RenderDown(benchmark::State& state) {
  core::CameraOptions down;
  down.mount_pitch_deg = 90;
  run(state, down);
}

void BM_RayCastHorizontal(benchmark::State& state) {
  const world::Forest& forest = bench_forest();
  int i = 0;
  for (auto _ : state) {
    const double a = 0.001 * (i++ % 6283);
    core::Ray ray{{0, 0, 1.5}, core::Vec3(std::cos(a), std::sin(a), -0.02).normalized()};
    benchmark::DoNotOptimize(forest.ray_cast(ray, 60.0));
  }
}

}  // namespace

namespace {
// The varied forest of issue 14, part 2, against BM_RenderFront (target: within 1.5x):
// undergrowth to 2.5 m at 0.05 per m^2, conifers, each forest's own appearance, and with
// state.range(0) = 1 the ground undulating by 0.5 m over 30 m.
void BM_RenderFrontVariedForest(benchmark::State& state) {
  static const world::Forest* forests[2] = {nullptr, nullptr};
  const bool uneven = state.range(0) == 1;
  if (forests[uneven] == nullptr) {
    world::WorldSpec spec;
    spec.seed = 3;
    spec.extent = {-80, -80, 80, 80};
    spec.tree_shape.undergrowth_per_m2 = 0.05;
    spec.tree_shape.conifer_share_max = 1.0;
    if (uneven) spec.ground.undulation_m = 0.5;
    spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, 3).stems_in(spec.extent);
    forests[uneven] = new world::Forest(world::build_forest(spec));
  }
  const world::Forest& forest = *forests[uneven];
  render::RenderOptions o;
  o.appearance.vary = true;
  const render::Renderer renderer{o};
  const core::PinholeCamera cam{core::CameraOptions{}};
  int i = 0;
  for (auto _ : state) {
    core::Pose T = pose_at(i++);
    T.translation().z() += forest.ground().height(T.translation().x(), T.translation().y());
    auto frame = renderer.render(forest, cam, T * cam.T_body_camera());
    benchmark::DoNotOptimize(frame.bgr.data);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
}  // namespace

BENCHMARK(BM_RenderFront)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrontVariedForest)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderDown)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RayCastHorizontal)->Unit(benchmark::kMicrosecond);

namespace {
// The downward camera over bare ground: the floor of the per-pixel cost.
void BM_RenderDownBareGround(benchmark::State& state) {
  const world::Forest empty({}, world::Ground{});
  const render::Renderer renderer{render::RenderOptions{}};
  core::CameraOptions down;
  down.mount_pitch_deg = 90;
  const core::PinholeCamera cam(down);
  int i = 0;
  for (auto _ : state) {
    auto frame = renderer.render(empty, cam, pose_at(i++) * cam.T_body_camera());
    benchmark::DoNotOptimize(frame.bgr.data);
  }
}
}  // namespace
BENCHMARK(BM_RenderDownBareGround)->Unit(benchmark::kMillisecond);

namespace {
// The realistic camera profile on a front frame (blur of a vehicle at 2 m/s yawing at
// 0.5 rad/s, vignetting, exposure, noise, JPEG): its cost beside BM_RenderFront's, for 1
// (no blur), 2 and 4 views over the exposure, on one thread, and with 4 views on two (the
// noise is drawn beside the blur).
void BM_CameraProfileRealistic(benchmark::State& state) {
  const core::OpenCvThreads threads(static_cast<int>(state.range(1)));
  const core::PinholeCamera cam{core::CameraOptions{}};
  const render::Renderer renderer{render::RenderOptions{}};
  const render::Frame frame =
      renderer.render(bench_forest(), cam, pose_at(3) * cam.T_body_camera());
  render::CameraProfileOptions o;
  o.profile = "realistic";
  o.blur_samples = static_cast<int>(state.range(0));
  const render::CameraProfile profile(o);
  render::CameraMotion motion;
  motion.v_camera_m_s = {0, 0, 2};
  motion.omega_camera_rad_s = {0, 0.5, 0};
  std::uint64_t seed = 0;
  for (auto _ : state) {
    cv::Mat out = profile.apply(frame.bgr, frame.depth_m, cam, motion, ++seed);
    benchmark::DoNotOptimize(out.data);
  }
}
}  // namespace
BENCHMARK(BM_CameraProfileRealistic)
    ->ArgNames({"views", "threads"})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({4, 1})
    ->Args({4, 2})
    ->Unit(benchmark::kMillisecond);

namespace {

// The camera profile's normal noise of one 320x240 colour frame: OpenCV's cv::RNG::fill
// (impl:0) and core::fill_normal_as_cv_rng (impl:1), the same floats.
void BM_NormalNoise(benchmark::State& state) {
  cv::Mat noise(240, 320, CV_32FC3);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const std::uint64_t s = core::mix64(++seed) | 1;
    if (state.range(0) == 0) {
      cv::RNG rng(s);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    } else {
      core::fill_normal_as_cv_rng(s, noise.ptr<float>(), noise.total() * 3);
    }
    benchmark::DoNotOptimize(noise.data);
  }
}
BENCHMARK(BM_NormalNoise)->ArgName("impl")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
}  // namespace
