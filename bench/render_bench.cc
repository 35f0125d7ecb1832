// Rendering speed at the paper's high clutter (one tree per 36 m^2), single-threaded.
// Targets (issue 2): front 320x240 colour + depth + classes <= 6.7 ms, downward <= 1 ms.
#include <benchmark/benchmark.h>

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

BENCHMARK(BM_RenderFront)->Unit(benchmark::kMillisecond);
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
