// Shards of an experiment: the runs of a plan split among N processes (a Slurm job array, GNU
// parallel, any scheduler; docs/cli.md, "Experiments on many machines"), each of which flies
// its share into one folder (or one each) before a merge writes the tables. The assignment is
// a function of the plan alone, so that every shard computes the same one wherever and
// whenever it starts: runs in descending order of estimated cost, each to the shard with the
// least cost so far (Graham's longest-processing-time rule, "Bounds on multiprocessing timing
// anomalies", SIAM J. Appl. Math. 17(2), 1969: at most 4/3 of the optimal longest shard).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "thicket/experiment/plan.h"

namespace thicket::experiment {

// "--shard K/N": shard `index` (0-based) of `count`.
struct Shard {
  int index = 0;
  int count = 1;
};

// Parses "K/N" (0 <= K < N, N >= 1); core::InputError naming `flag` and the rule otherwise.
Shard parse_shard(const std::string& text, const std::string& flag = "--shard");

// What one run of a condition is expected to cost in wall seconds on one core: the simulated
// time (distance over cruise speed) times the wall seconds per simulated second of its modes,
// plus the setup of a run (forest, library, pictures). The factors come from the realtime
// factors measured here (docs/results.md); only their ratios matter for the assignment.
struct CostModel {
  double setup_s = 1.0;                         // per run: forest, library, overhead picture
  double known_obstacles_s_per_sim_s = 0.004;   // realtime factor about 250
  double groundtruth_depth_s_per_sim_s = 0.05;  // about 20 (rendered depth)
  double stereo_depth_s_per_sim_s = 0.15;       // SGBM on a rendered pair
  double monocular_s_per_sim_s = 0.2;           // about 5 (features and regressor)
  double flow_pose_s_per_sim_s = 0.02;          // the downward camera at 20 Hz, its odometry
  double min_speed_m_s = 0.1;                   // floor of the cruise speed in the estimate
};
double estimated_cost_s(const ResolvedCondition& r, const CostModel& model = {});

// One run of the plan and the shard that flies it.
struct PlannedRun {
  std::size_t condition = 0;  // index into the resolved conditions
  std::uint64_t seed = 0;
  double cost_s = 0;  // estimated_cost_s of its condition
  int shard = 0;      // in [0, count)
};

// Every (condition, seed) in plan order, each assigned to one of `count` shards by the rule
// above (ties: plan order, then the lowest shard), deterministic.
std::vector<PlannedRun> plan_runs(const std::vector<ResolvedCondition>& conditions,
                                  const std::vector<std::uint64_t>& seeds, int count,
                                  const CostModel& model = {});

}  // namespace thicket::experiment
