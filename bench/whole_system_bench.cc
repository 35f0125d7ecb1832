// The whole system of `make run` (Dey, Shankar, Zeng et al.: quadrotor, monocular depth with
// multiple predictions, downward-camera odometry, receding horizon control) flown 100 m of the
// seeded high-clutter forest, per depth model and thread count. Models are CLS on the bench's
// 24 frame pairs: every group (flow by Farneback), and the budgeted prefix of `make run`
// (hog, laws, structure_tensor, radon, tree: no flow, so one front frame per cycle).
// BM_WholeSystem/<model>/<threads>/<camera>: model 0 = all groups, 1 = the prefix; camera 0 =
// the realistic camera (`make run`'s world: with latency and breeze), 1 = the clean camera in
// the same world (render.camera.profile clean). Counters: realtime_factor (simulated / wall
// time), perception_ms_p50, and speedup, the real-time factor over that of all groups on one
// thread with the realistic camera flown in the same run (the baseline).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core/utility.hpp>

#include "bench_frames.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/experiment/episode.h"
#include "thicket/experiment/settings.h"

namespace {

using namespace thicket;

// The bench's CLS model of the groups, saved where the episode reads it.
std::string bench_model(const std::vector<std::string>& groups, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("thicket_bench_" + name + ".yml");
  bench::bench_depth_model(groups).save(path.string());
  return path.string();
}

const std::string& model_path(int which) {
  static const std::string all = bench_model(perception::feature_group_names(), "all");
  static const std::string prefix = bench_model(bench::kMakeRunGroups, "prefix");
  return which == 0 ? all : prefix;
}

experiment::EpisodeSummary fly(int which, int threads, int camera = 0) {
  experiment::Settings s;
  s.flight.distance_m = 100;
  if (camera == 1) s.render.camera.profile = "clean";
  experiment::EpisodeSpec spec;
  spec.scenario = experiment::Scenario::kWholeSystem;
  spec.model_path = model_path(which);
  spec.seed = 1;
  spec.depth_examples = false;
  const core::OpenCvThreads t(threads <= 1 ? 0 : threads);
  auto setup = experiment::build_episode(s, experiment::resolve_spec(spec));
  const auto flight = experiment::fly_episode(*setup);
  return experiment::summarize_episode(*setup, flight);
}

double baseline_rtf() {
  static const double rtf = fly(0, 1).realtime_factor;
  return rtf;
}

void BM_WholeSystem(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const int camera = static_cast<int>(state.range(2));
  model_path(which);
  const double base = baseline_rtf();
  experiment::EpisodeSummary last;
  for (auto _ : state) last = fly(which, threads, camera);
  state.counters["realtime_factor"] = last.realtime_factor;
  state.counters["perception_ms_p50"] = last.perception_ms_p50;
  state.counters["speedup"] = last.realtime_factor / base;
  state.counters["interventions"] = last.interventions;
}
BENCHMARK(BM_WholeSystem)
    ->ArgsProduct({{0, 1}, {1, 2}, {0}})
    ->Args({1, 1, 1})
    ->Args({1, 2, 1})
    ->ArgNames({"model", "threads", "camera"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
