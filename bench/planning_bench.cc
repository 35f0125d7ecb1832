// Receding-horizon replanning speed, single thread. Target (issue 5): BM_Replan (the default
// library of 78 of 2401 trajectories, 3 interpretations, 30 000 memory points) <= 1 ms.
// BM_Replan/<points per memory> scores the library through the voxel-grid index,
// BM_ReplanBruteForce/<points per memory> by linear scans; BM_MemoryCycle/<points> adds one
// frame of 300 patch points to a memory of that size, rescoring and rebuilding its index (what
// each memory costs per camera frame besides the replan).
//
// The memories hold points on the camera-facing halves of trunks (0.15-0.25 m radius, 0-4 m
// high) at one tree per 36 m^2 over 1-13 m ahead and 7 m to either side; the three
// interpretations shift each point along its ray from the vehicle by -25 %, 0, +25 % (near,
// nominal, far), as the error look-up table does.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "thicket/planning/planner.h"

namespace {

using namespace thicket;

const planning::TrajectoryLibrary& library() {
  static const planning::TrajectoryLibrary lib = planning::TrajectoryLibrary::build({});
  return lib;
}

std::vector<planning::FadingMemory> memories(int points_per_memory) {
  std::mt19937_64 rng(5);
  const double area = 12.0 * 14.0;
  const int trees = static_cast<int>(std::lround(area / 36.0));
  std::uniform_real_distribution<double> tx(1, 13), ty(-7, 7), tr(0.15, 0.25), u(0, 1);
  struct Trunk {
    double x, y, r;
  };
  std::vector<Trunk> trunks;
  for (int i = 0; i < trees; ++i) trunks.push_back({tx(rng), ty(rng), tr(rng)});
  std::vector<planning::FadingMemory> m(3);
  const double scale[3] = {0.75, 1.0, 1.25};
  std::vector<std::vector<core::Vec3>> pts(3);
  for (int i = 0; i < points_per_memory; ++i) {
    const Trunk& t = trunks[static_cast<std::size_t>(i) % trunks.size()];
    const double facing = std::atan2(-t.y, -t.x);
    const double a = facing + (u(rng) - 0.5) * core::kPi;
    const core::Vec3 p(t.x + t.r * std::cos(a), t.y + t.r * std::sin(a), 4.0 * u(rng));
    for (int k = 0; k < 3; ++k) {
      const core::Vec3 ray = p - core::Vec3(0, 0, 1.5);
      pts[static_cast<std::size_t>(k)].push_back(core::Vec3(0, 0, 1.5) + scale[k] * ray);
    }
  }
  for (int k = 0; k < 3; ++k) {
    // Spread over 1.5 s of frames so that the scores differ.
    const auto& all = pts[static_cast<std::size_t>(k)];
    const std::size_t per = (all.size() + 29) / 30;
    for (std::size_t f = 0; f * per < all.size(); ++f) {
      std::vector<core::Vec3> frame(
          all.begin() + static_cast<std::ptrdiff_t>(f * per),
          all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), (f + 1) * per)));
      m[static_cast<std::size_t>(k)].add(frame, 0.05 * static_cast<double>(f));
    }
    m[static_cast<std::size_t>(k)].update(1.5);
  }
  return m;
}

void replan(benchmark::State& state, const std::string& query) {
  planning::PlannerOptions o;
  o.spatial_query = core::enum_from_name<planning::SpatialQuery>(query, "query");
  const planning::RecedingHorizonPlanner planner(library(), o);
  const std::vector<planning::FadingMemory> m = memories(static_cast<int>(state.range(0)));
  const std::vector<const planning::FadingMemory*> ptrs{&m[0], &m[1], &m[2]};
  const core::Pose T = core::pose_from_xyz_ypr({0, 0, 1.5}, 0, 0, 0);
  int best = 0;
  planner.plan(ptrs, T, {});  // builds the indices
  for (auto _ : state) {
    const planning::PlanResult r = planner.plan(ptrs, T, {});
    best = r.best;
    benchmark::DoNotOptimize(best);
  }
  state.counters["trajectories"] = static_cast<double>(library().size());
  state.counters["points_total"] = static_cast<double>(m[0].size() + m[1].size() + m[2].size());
  state.counters["best"] = best;
}

void BM_Replan(benchmark::State& state) { replan(state, "index"); }
void BM_ReplanBruteForce(benchmark::State& state) { replan(state, "brute_force"); }
BENCHMARK(BM_Replan)->Arg(10000)->Arg(30000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReplanBruteForce)->Arg(10000)->Arg(30000)->Unit(benchmark::kMillisecond);

void BM_MemoryCycle(benchmark::State& state) {
  std::vector<planning::FadingMemory> m = memories(static_cast<int>(state.range(0)));
  planning::FadingMemoryOptions o;
  o.capacity = static_cast<int>(state.range(0));  // stays at its size: oldest out
  planning::FadingMemory memory(o);
  std::vector<core::Vec3> all;
  for (const auto& p : m[1].points()) all.push_back(p.p_local);
  memory.add(all, 1.5);
  std::vector<core::Vec3> frame(all.begin(), all.begin() + 300);
  double t = 1.5;
  for (auto _ : state) {
    t += 0.05;
    memory.add(frame, t);
    benchmark::DoNotOptimize(memory.score_within({3, 0, 1.5}, 0.5));  // rebuilds the index
  }
}
BENCHMARK(BM_MemoryCycle)->Arg(10000)->Arg(30000)->Unit(benchmark::kMicrosecond);

}  // namespace
