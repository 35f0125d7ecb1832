// Anytime depth prediction under a feature-time budget (Dey, Shankar, Zeng et al., sec.
// "Budgeted Feature Selection"; Hu, Grubb, Bagnell, Hebert 2014): on 320x240 frame pairs of
// the simulated forest (one tree per 36 m^2), single-threaded (cv::setNumThreads(1)), each
// group is timed on the bench's frames (thread CPU time, as `thicket features time`), the
// groups are ordered by OMP, a CLS model is trained per prefix, and
// BM_DepthPredictBudget/<ms> predicts with the longest prefix within <ms> (counters: `groups`
// in the prefix, `prefix_ms` its measured cost). The time should fall with the budget. On a
// shared machine the CPU column is the one to read.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <opencv2/core/utility.hpp>

#include "bench_frames.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/feature_selection.h"
#include "thicket/perception/patch_labels.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/training_flight.h"
#include "thicket/world/world_file.h"

namespace {

using namespace thicket;

// The OMP sequence on the bench's frames with costs measured here, and a predictor per prefix.
struct Anytime {
  std::vector<double> cumulative_ms;
  std::vector<std::string> names;                                       // in sequence order
  std::vector<std::unique_ptr<perception::DepthPredictor>> predictors;  // [k]: first k + 1
};

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

std::size_t index_of(const std::string& name) {
  const auto& all = perception::feature_group_names();
  return static_cast<std::size_t>(std::find(all.begin(), all.end(), name) - all.begin());
}

const Anytime& anytime() {
  static const Anytime a = [] {
    cv::setNumThreads(1);
    const auto& all = perception::feature_group_names();
    const perception::FeatureExtractor ex(all, {}, bench::bench_tree_classifier());
    const perception::PatchGrid grid(320, 240);
    perception::RowMatrixXf x(
        static_cast<Eigen::Index>(bench::bench_pairs().size()) * grid.patch_count(), ex.dims());
    Eigen::VectorXf y(x.rows());
    // Costs as `thicket features time` measures them: thread CPU time of each group alone.
    std::vector<std::vector<double>> ms(all.size());
    cv::Mat block;
    Eigen::Index r = 0;
    for (const auto& pair : bench::bench_pairs()) {
      const auto frame = perception::make_feature_frame(pair.prev, pair.cur);
      for (std::size_t g = 0; g < all.size(); ++g) {
        const double t0 = thread_cpu_ms();
        ex.group(g).compute(frame, grid, block);
        ms[g].push_back(thread_cpu_ms() - t0);
      }
      const cv::Mat f = ex.compute(frame, grid);
      const auto labels = perception::patch_depth_labels(pair.depth_m, grid);
      for (int k = 0; k < f.rows; ++k, ++r) {
        std::copy(f.ptr<float>(k), f.ptr<float>(k) + f.cols, x.row(r).data());
        y[r] = labels[static_cast<std::size_t>(k)];
      }
    }
    std::vector<double> costs;
    for (auto& v : ms) {
      std::sort(v.begin(), v.end());
      costs.push_back(v[v.size() / 2]);
    }
    const Eigen::Index half = x.rows() * 3 / 4;
    const Eigen::VectorXf log_y = y.head(half).array().log().matrix();
    const perception::WhitenedGroups white(
        perception::group_moments(x.topRows(half), log_y, ex.layout()));
    const auto steps = perception::greedy_sequence(
        white, costs, perception::SelectionMethod::kOrthogonalMatchingPursuit);
    Anytime out;
    std::vector<perception::GroupSlice> prefix;
    for (const auto& s : steps) {
      out.cumulative_ms.push_back(s.cumulative_ms);
      out.names.push_back(s.name);
      const auto& g = ex.layout()[static_cast<std::size_t>(s.group)];
      perception::FeatureLayout layout{320, 240, 16, {}};
      prefix.push_back(g);
      int offset = 0;
      for (const auto& p : prefix) {
        layout.groups.push_back({p.name, offset, p.dims});
        offset += p.dims;
      }
      perception::RowMatrixXf xp(x.rows(), offset);
      for (const auto& p : layout.groups) {
        xp.middleCols(p.offset, p.dims) =
            x.middleCols(ex.layout()[index_of(p.name)].offset, p.dims);
      }
      auto model = perception::DepthModel::train(
          layout, xp.topRows(half), y.head(half), xp.bottomRows(x.rows() - half),
          y.tail(x.rows() - half), {}, bench::bench_tree_classifier());
      out.predictors.push_back(std::make_unique<perception::DepthPredictor>(
          std::move(model), perception::FeatureOptions{}));
    }
    return out;
  }();
  return a;
}

void BM_DepthPredictBudget(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& a = anytime();
  const double budget_ms = static_cast<double>(state.range(0));
  const int k = perception::longest_prefix_within(a.cumulative_ms, budget_ms);
  if (k == 0) {
    state.SkipWithError("budget below the first group's cost");
    return;
  }
  std::string label;
  for (int i = 0; i < k; ++i) label += (i ? "+" : "") + a.names[static_cast<std::size_t>(i)];
  const auto& p = *a.predictors[static_cast<std::size_t>(k - 1)];
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& pair = bench::bench_pairs()[i++ % bench::bench_pairs().size()];
    auto maps = p.predict(pair.prev, pair.cur);
    benchmark::DoNotOptimize(maps.nominal.data);
  }
  state.counters["groups"] = k;
  state.counters["prefix_ms"] = a.cumulative_ms[static_cast<std::size_t>(k - 1)];
  state.SetLabel(label);
}

}  // namespace

BENCHMARK(BM_DepthPredictBudget)
    ->Arg(1)
    ->Arg(2)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Arg(40)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
