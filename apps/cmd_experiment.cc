// thicket experiment: every (condition, seed) of a plan flown into DIR/runs/<condition>/
// seed-<n>/ on a pool of worker threads, resumable, then the tables and plots of the paper's
// "Experiments" section (Dey, Shankar, Zeng et al.) with 95 % confidence intervals. On many
// machines: --shard K/N flies one share, --merge writes the tables of all (--list for other
// schedulers).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/output.h"
#include "thicket/core/parallel.h"
#include "thicket/core/progress.h"
#include "thicket/experiment/episode.h"
#include "thicket/experiment/merge.h"
#include "thicket/experiment/plan.h"
#include "thicket/experiment/plots.h"
#include "thicket/experiment/results.h"
#include "thicket/experiment/run_claim.h"
#include "thicket/experiment/run_folders.h"
#include "thicket/experiment/shards.h"

namespace thicket::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The progress bar in metres flown, shared by the workers.
class SharedProgress {
 public:
  SharedProgress(std::size_t total_m, bool enabled)
      : enabled_(enabled), bar_("flying, m", total_m, enabled) {}

  // One run's flown metres now (of `planned_m`, its share of the total); `counted_m` is the
  // worker's tally.
  void flown(double now_m, long planned_m, long& counted_m) {
    const long now = std::min(planned_m, static_cast<long>(std::floor(now_m)));
    if (now <= counted_m) return;
    std::lock_guard<std::mutex> lock(mutex_);
    bar_.advance(static_cast<std::size_t>(now - counted_m));
    counted_m = now;
  }
  void line(const std::string& text) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "\r%-110s\n", text.c_str());
  }

 private:
  bool enabled_;
  std::mutex mutex_;
  core::Progress bar_;
};

struct Job {
  const experiment::ResolvedCondition* condition;
  std::uint64_t seed;
  fs::path dir;
};

std::string run_line(const std::string& name, std::uint64_t seed,
                     const experiment::EpisodeSummary& m) {
  char buf[200];
  std::snprintf(
      buf, sizeof buf,
      "  %s seed %llu: %.0f m toward the goal, %d interventions, %.1f %% of %d trees avoided, "
      "realtime x%.1f",
      name.c_str(), static_cast<unsigned long long>(seed), m.progress_m,
      static_cast<int>(m.interventions), m.trees_avoided_pct, static_cast<int>(m.trees_encountered),
      m.realtime_factor);
  return buf;
}

void fly_all(const std::vector<Job>& jobs, int workers, SharedProgress& progress) {
  core::parallel_for(jobs.size(), workers, [&](std::size_t i) {
    const Job& job = jobs[i];
    const experiment::ResolvedCondition& r = *job.condition;
    experiment::EpisodeSpec spec = r.condition.spec;
    spec.seed = job.seed;
    const long planned = std::lround(r.settings.flight.distance_m);
    long counted = 0;
    try {
      const auto outcome = experiment::run_episode(
          r.settings_of(job.seed), spec, job.dir,
          [&](double flown_m, double) { progress.flown(flown_m, planned, counted); });
      progress.flown(static_cast<double>(planned), planned, counted);
      progress.line(run_line(r.condition.name, job.seed, outcome.summary));
    } catch (const core::InputError& e) {
      throw core::InputError(r.condition.name + " seed " + std::to_string(job.seed) + ": " +
                             e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(r.condition.name + " seed " + std::to_string(job.seed) + ": " +
                               e.what());
    }
  });
}

// The tables (and plots) of every run in `out`.
void write_tables(const Common& c, const ExperimentArgs& a, const fs::path& out,
                  const experiment::ExperimentPlan& plan,
                  const std::vector<experiment::ResolvedCondition>& resolved) {
  const auto other = experiment::runs_of_other_seeds(out, resolved, plan.seeds);
  if (!other.empty()) {
    throw core::InputError(out.string() + ": holds " + std::to_string(other.size()) +
                           " finished runs of seeds this command does not read, first " +
                           other.front() + "; pass the --seeds they were flown with (now " +
                           std::to_string(plan.seeds.size()) + " seeds)");
  }
  const auto runs = experiment::read_runs(out, resolved, plan.seeds);
  const experiment::ExperimentTables tables = experiment::make_tables(plan, resolved, runs);
  {
    core::StagedOutput staged(out);
    staged.write("results.csv", tables.csv);
    staged.write("results.json", tables.json.dump(2) + "\n");
    staged.write("table.md", tables.markdown);
    staged.commit();
  }
  say(c, "\n" + tables.markdown);
  say(c, "wrote " + out.string() + "/{results.csv,results.json,table.md}");
  if (a.no_plots) return;
  const experiment::PlotOutcome plots = experiment::plot_experiment(out / "results.json");
  if (plots.drawn) {
    say(c, plots.message);
  } else {
    std::cerr << "thicket: warning: " << plots.message << "\n";
  }
}

// --list: the runs (of one shard), those already in an --out given left out.
void list_runs(const Common& c, const experiment::Shard& shard,
               const experiment::ExperimentPlan& plan,
               const std::vector<experiment::ResolvedCondition>& resolved) {
  for (const auto& run : experiment::runs_left(c.out, resolved, plan.seeds, shard)) {
    std::printf("%s\t%llu\t%.1f\n", resolved[run.condition].condition.name.c_str(),
                static_cast<unsigned long long>(run.seed), run.cost_s);
  }
  std::fflush(stdout);
}

}  // namespace

void cmd_experiment(const Settings& s, const Common& c, const ExperimentArgs& a) {
  if (a.jobs < 1) throw core::InputError("--jobs " + std::to_string(a.jobs) + ": must be >= 1");
  if (!a.from.empty() && !a.merge) {
    throw core::InputError("--from: only with --merge (the folders whose runs are merged)");
  }
  if (a.merge && (!a.shard.empty() || a.list)) {
    throw core::InputError(std::string("--merge: not with ") + (a.list ? "--list" : "--shard") +
                           " (a merge flies nothing: it gathers every run and writes the tables)");
  }
  const experiment::Shard shard =
      a.shard.empty() ? experiment::Shard{} : experiment::parse_shard(a.shard);
  experiment::ExperimentPlan plan = experiment::load_plan(a.plan);
  if (a.seeds > 0) {
    plan.seeds.clear();
    for (int seed = 1; seed <= a.seeds; ++seed) plan.seeds.push_back(seed);
  }
  const auto resolved = experiment::resolve_plan(plan, s, c.sets);
  if (a.list) return list_runs(c, shard, plan, resolved);

  const fs::path out = c.out.empty() ? fs::path("experiment-" + plan.name) : fs::path(c.out);
  // Like fly and dataset: only a new or empty folder, or an earlier experiment (resumed).
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw core::InputError(out.string() + ": exists and is not a folder; choose another --out");
  }
  if (fs::is_directory(out) && !fs::is_empty(out) && !fs::is_directory(out / "runs")) {
    throw core::InputError(out.string() +
                           ": exists and is not an earlier experiment (no runs/); choose "
                           "another --out");
  }
  if (a.merge) {
    std::vector<fs::path> from(a.from.begin(), a.from.end());
    const auto merged = experiment::gather_runs(out, from, resolved, plan.seeds);
    say(c, "experiment " + plan.name + ": merged " + std::to_string(merged.present) + " runs in " +
               out.string() + " and " + std::to_string(merged.copied) + " copied in from " +
               std::to_string(from.size()) + " folder" + (from.size() == 1 ? "" : "s"));
    return write_tables(c, a, out, plan, resolved);
  }
  std::vector<Job> jobs;
  std::vector<std::unique_ptr<experiment::RunClaim>> claims;  // held while the runs fly
  std::vector<std::string> elsewhere;  // runs of this shard another process is flying
  std::size_t done = 0, total_m = 0;
  const bool fresh = !fs::exists(out);  // a failure before any flight leaves no folder then
  try {
    for (const auto& r : resolved) {
      const fs::path dir = out / "runs" / r.condition.name;
      fs::create_directories(dir);
      experiment::record_condition(dir, r);
    }
    for (const auto& run : experiment::plan_runs(resolved, plan.seeds, shard.count)) {
      if (run.shard != shard.index) continue;
      const experiment::ResolvedCondition& r = resolved[run.condition];
      const fs::path dir = out / "runs" / r.condition.name;
      const fs::path run_dir = dir / ("seed-" + std::to_string(run.seed));
      auto claim = std::make_unique<experiment::RunClaim>(run_dir);
      if (!claim->held()) {
        elsewhere.push_back(experiment::run_dir_name(r.condition.name, run.seed) + " (" +
                            claim->holder() + ")");
        continue;
      }
      experiment::clear_unfinished(dir, run_dir);
      if (fs::exists(run_dir / "summary.json")) {
        ++done;
        continue;
      }
      jobs.push_back({&r, run.seed, run_dir});
      claims.push_back(std::move(claim));
      total_m += static_cast<std::size_t>(std::lround(r.settings.flight.distance_m));
    }
  } catch (...) {
    claims.clear();
    std::error_code ec;
    if (fresh) fs::remove_all(out, ec);
    throw;
  }
  const int workers =
      std::min<int>(a.jobs, static_cast<int>(std::max<std::size_t>(jobs.size(), 1)));
  const std::string share =
      a.shard.empty() ? ""
                      : ", shard " + a.shard + " (" +
                            std::to_string(jobs.size() + done + elsewhere.size()) + " runs)";
  say(c, "experiment " + plan.name + ": " + std::to_string(plan.conditions.size()) +
             " conditions x " + std::to_string(plan.seeds.size()) + " seeds into " + out.string() +
             share + "; " + std::to_string(jobs.size()) + " runs to fly (" +
             std::to_string(total_m) + " m), " + std::to_string(done) + " done before; " +
             std::to_string(workers) + " worker" + (workers > 1 ? "s" : ""));
  if (!jobs.empty()) {
    const core::OpenCvThreads sequential(0);
    SharedProgress progress(total_m, !c.quiet);
    try {
      fly_all(jobs, workers, progress);
    } catch (...) {
      say(c, "stopped; the runs that finished are kept: run the same command again to resume");
      throw;
    }
  }
  claims.clear();
  std::string others;
  for (const auto& e : elsewhere) others += "\n  " + e;
  if (!a.shard.empty()) {
    if (!elsewhere.empty()) {
      std::cerr << "thicket: warning: " << elsewhere.size()
                << " runs of this shard are being flown by other processes (their claims, "
                   "PID@HOST; a claim of a machine that crashed: delete runs/<condition>/"
                   ".seed-<n>.claim):"
                << others << "\n";
    }
    say(c, "shard " + a.shard + " done; once every shard is: thicket experiment --plan " + a.plan +
               " --out " + out.string() + " --merge");
    return;
  }
  if (!elsewhere.empty()) {
    throw core::InputError(out.string() + ": " + std::to_string(elsewhere.size()) +
                           " runs are being flown by other processes (PID@HOST): run this "
                           "command again, or --merge, once they are done" +
                           others);
  }
  write_tables(c, a, out, plan, resolved);
}

}  // namespace thicket::app
