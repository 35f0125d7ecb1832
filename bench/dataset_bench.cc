// `dataset generate` (the depth predictor's training data; Dey, Shankar, Zeng et al., sec.
// "Depth Prediction") in the proportions of `make run`'s set: 600 frame pairs in 15 forests of
// 40, the tree classifier trained on a tenth of them (`make run`: 150 of 1,500), ground-truth
// labels, the realistic camera, into a temporary folder.
// BM_DatasetGenerate/<groups>/<threads>: groups 0 = every group, 1 = the budgeted prefix of
// `make run`'s model (hog, laws, structure_tensor, radon, tree). Counters: pairs_per_s, end to
// end, and speedup, that rate over the one of every group on one thread generated in the same
// run (the baseline).
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_frames.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/experiment/dataset_generation.h"
#include "thicket/experiment/settings.h"
#include "thicket/perception/feature_set.h"

namespace {

using namespace thicket;

constexpr int kFrames = 600;

// Pairs per second of one generation, end to end.
double generate(int groups, int threads) {
  experiment::Settings s;
  s.dataset.tree_training_frames = kFrames / 10;
  const std::vector<std::string>& names =
      groups == 0 ? perception::feature_group_names() : bench::kMakeRunGroups;
  const auto dir = std::filesystem::temp_directory_path() / "thicket_bench_dataset";
  std::filesystem::remove_all(dir);
  const core::OpenCvThreads t(threads);  // 1: one worker (0 would still report two)
  const auto start = std::chrono::steady_clock::now();
  experiment::generate_dataset(s, kFrames, "groundtruth", names, 101, dir);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  std::filesystem::remove_all(dir);
  return kFrames / wall.count();
}

double baseline_rate() {
  static const double rate = generate(0, 1);
  return rate;
}

void BM_DatasetGenerate(benchmark::State& state) {
  const int groups = static_cast<int>(state.range(0)), threads = static_cast<int>(state.range(1));
  const double base = baseline_rate();
  double rate = 0;
  for (auto _ : state) rate = generate(groups, threads);
  state.counters["pairs_per_s"] = rate;
  state.counters["speedup"] = rate / base;
}
BENCHMARK(BM_DatasetGenerate)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"groups", "threads"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
