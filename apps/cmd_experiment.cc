// thicket experiment: every (condition, seed) of a plan flown into DIR/runs/<condition>/
// seed-<n>/ on a pool of worker threads, resumable, then the tables and plots of the paper's
// "Experiments" section (Dey, Shankar, Zeng et al.) with 95 % confidence intervals.
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <sstream>
#include <thread>

#include "commands.h"
#include "episode.h"
#include "experiment_plan.h"
#include "experiment_plots.h"
#include "experiment_results.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/core/progress.h"

namespace thicket::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// One condition made concrete: its settings (the command's, then the plan's overrides, then
// --set again so that the command line wins) and its resolved spec.
struct Resolved {
  ExperimentCondition condition;
  Settings settings;
  std::string settings_yaml;  // the whole resolved configuration, to detect a changed one
};

std::unique_ptr<Resolved> resolve(const Settings& base, const Common& c,
                                  const ExperimentCondition& cond, const std::string& plan_path) {
  auto r = std::make_unique<Resolved>();
  r->condition = cond;
  r->settings = base;
  core::ConfigSchema schema;
  describe(schema, r->settings);
  for (const auto& s : cond.settings) schema.set(s.assignment, s.source);
  for (const auto& s : c.sets) schema.set(s);
  schema.validate();
  r->settings_yaml = schema.dump_yaml();
  const std::string where = plan_path + ": condition " + cond.name + ": ";
  EpisodeSpec& spec = r->condition.spec;
  try {
    spec = resolve_spec(spec);
  } catch (const core::InputError& e) {
    throw core::InputError(where + e.what());
  }
  if (spec.speed_m_s == 0) spec.speed_m_s = r->settings.stack.pursuit.max_speed_m_s;
  // Files a run would stop on, checked before any flying.
  const auto need = [&](const std::string& path, const std::string& what,
                        const std::string& hint = "") {
    if (!path.empty() && !fs::exists(path)) {
      throw core::InputError(where + what + " " + path + " not found (" + hint +
                             "relative paths are taken from the working folder " +
                             fs::current_path().string() + ")");
    }
  };
  need(spec.world_path, "world_path");
  need(spec.stem_map_path, "stem_map_path");
  need(spec.virtual_obstacles_path, "virtual_obstacles_path");
  if (spec.perception == "monocular") {
    if (spec.model_path.empty()) {
      need(kDefaultModelPath, "the default depth model", "make run trains it, or set model_path; ");
    } else {
      need(spec.model_path, "model_path");
    }
  }
  return r;
}

// What a condition's runs were flown with; a folder flown otherwise is not resumed.
json condition_record(const Resolved& r) {
  const auto& s = r.condition.spec;
  json settings = json::array();
  for (const auto& set : r.condition.settings) settings.push_back(set.assignment);
  json record = spec_to_json(s);
  record["name"] = r.condition.name;
  record["settings"] = settings;
  return record;
}

constexpr const char* kSettingsHeader = "# The configuration this condition was flown with.\n";

// Writes runs/<name>/condition.json and settings.yml, or checks them against an earlier start.
void record_condition(const fs::path& dir, const Resolved& r) {
  const json record = condition_record(r);
  const fs::path record_path = dir / "condition.json", yaml_path = dir / "settings.yml";
  if (fs::exists(record_path)) {
    json before;
    try {
      before = json::parse(read_text(record_path));
    } catch (const json::exception&) {
    }
    const std::string fix =
        "; fly into another --out, or delete " + dir.string() + " to fly this condition again";
    if (before != record) {
      throw core::InputError(dir.string() + " was flown with another condition (" +
                             record_path.string() + ": " + before.dump() + ")" + fix);
    }
    std::string yaml = read_text(yaml_path);
    if (yaml.rfind(kSettingsHeader, 0) == 0) yaml.erase(0, std::string(kSettingsHeader).size());
    if (yaml != r.settings_yaml) {
      std::istringstream a(yaml), b(r.settings_yaml);
      std::string la, lb;
      while (std::getline(a, la) && std::getline(b, lb) && la == lb) {
      }
      throw core::InputError(dir.string() + " was flown with another configuration (" +
                             yaml_path.string() + " has '" + la + "', now '" + lb + "')" + fix);
    }
    return;
  }
  core::StagedOutput out(dir);
  std::ofstream(out.stage("condition.json")) << record.dump(2) << "\n";
  std::ofstream(out.stage("settings.yml")) << kSettingsHeader << r.settings_yaml;
  out.commit();
}

// Whether `dir` holds a staged file that was never renamed into place (".name.tmp-PID").
bool holds_staged(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name[0] == '.' && name.find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

// A run folder without summary.json, or with files still staged (a kill while its files were
// renamed into place), was not finished: remove it; and the temporary folders of episodes
// whose process has died (a kill leaves them beside the run folders).
void clear_unfinished(const fs::path& condition_dir, const fs::path& run_dir) {
  if (fs::exists(run_dir) && (!fs::exists(run_dir / "summary.json") || holds_staged(run_dir))) {
    fs::remove_all(run_dir);
  }
  std::string prefix = ".";
  prefix += run_dir.filename().string();
  prefix += ".tmp-";
  for (const auto& entry : fs::directory_iterator(condition_dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::atol(name.c_str() + prefix.size());
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      fs::remove_all(entry.path());
    }
  }
}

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
  const Resolved* condition;
  std::uint64_t seed;
  fs::path dir;
};

std::string run_line(const std::string& name, std::uint64_t seed, const json& j) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "  %s seed %llu: %.0f m, %d interventions, %.1f %% of %d trees avoided, "
                "realtime x%.1f",
                name.c_str(), static_cast<unsigned long long>(seed), j.value("distance_m", 0.0),
                j.value("interventions", 0), j.value("trees_avoided_pct", 0.0),
                j.value("trees_encountered", 0), j.value("realtime_factor", 0.0));
  return buf;
}

// OpenCV single-threaded while the workers run: each episode keeps to one core.
class OpenCvSequential {
 public:
  OpenCvSequential() : before_(cv::getNumThreads()) { cv::setNumThreads(0); }
  ~OpenCvSequential() { cv::setNumThreads(before_); }

 private:
  int before_;
};

void fly_all(const std::vector<Job>& jobs, int workers, SharedProgress& progress) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto work = [&] {
    while (!stop) {
      const std::size_t i = next++;
      if (i >= jobs.size()) return;
      const Job& job = jobs[i];
      const Resolved& r = *job.condition;
      EpisodeSpec spec = r.condition.spec;
      spec.seed = job.seed;
      const long planned = std::lround(spec.distance_m);
      long counted = 0;
      try {
        const auto outcome = run_episode(r.settings, spec, job.dir, [&](double flown_m, double) {
          progress.flown(flown_m, planned, counted);
        });
        progress.flown(static_cast<double>(planned), planned, counted);
        progress.line(run_line(r.condition.name, job.seed, outcome.summary));
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) {
          const std::string what =
              r.condition.name + " seed " + std::to_string(job.seed) + ": " + e.what();
          if (dynamic_cast<const core::InputError*>(&e) != nullptr) {
            error = std::make_exception_ptr(core::InputError(what));
          } else {
            error = std::make_exception_ptr(std::runtime_error(what));
          }
        }
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

void cmd_experiment(const Settings& s, const Common& c, const ExperimentArgs& a) {
  if (a.jobs < 1) throw core::InputError("--jobs " + std::to_string(a.jobs) + ": must be >= 1");
  const ExperimentPlan plan = load_plan(a.plan);
  std::vector<std::unique_ptr<Resolved>> resolved;
  for (const auto& cond : plan.conditions) resolved.push_back(resolve(s, c, cond, a.plan));

  const fs::path out = c.out.empty() ? fs::path("experiment-" + plan.name) : fs::path(c.out);
  std::vector<Job> jobs;
  std::size_t done = 0, total_m = 0;
  for (const auto& r : resolved) {
    const fs::path dir = out / "runs" / r->condition.name;
    fs::create_directories(dir);
    record_condition(dir, *r);
    for (auto seed : plan.seeds) {
      const fs::path run_dir = dir / ("seed-" + std::to_string(seed));
      clear_unfinished(dir, run_dir);
      if (fs::exists(run_dir / "summary.json")) {
        ++done;
        continue;
      }
      jobs.push_back({r.get(), seed, run_dir});
      total_m += static_cast<std::size_t>(std::lround(r->condition.spec.distance_m));
    }
  }
  const int workers =
      std::min<int>(a.jobs, static_cast<int>(std::max<std::size_t>(jobs.size(), 1)));
  say(c, "experiment " + plan.name + ": " + std::to_string(plan.conditions.size()) +
             " conditions x " + std::to_string(plan.seeds.size()) + " seeds into " + out.string() +
             "; " + std::to_string(jobs.size()) + " runs to fly (" + std::to_string(total_m) +
             " m), " + std::to_string(done) + " done before; " + std::to_string(workers) +
             " worker" + (workers > 1 ? "s" : ""));
  if (!jobs.empty()) {
    const OpenCvSequential sequential;
    SharedProgress progress(total_m, !c.quiet);
    try {
      fly_all(jobs, workers, progress);
    } catch (...) {
      say(c, "stopped; the runs that finished are kept: run the same command again to resume");
      throw;
    }
  }

  std::vector<RunRecord> runs;
  for (const auto& r : resolved) {
    for (auto seed : plan.seeds) {
      RunRecord rec;
      rec.condition = r->condition.name;
      rec.seed = seed;
      rec.dir = "runs/" + r->condition.name + "/seed-" + std::to_string(seed);
      const fs::path summary = out / rec.dir / "summary.json";
      try {
        rec.summary = json::parse(read_text(summary));
      } catch (const json::exception& e) {
        throw core::InputError(summary.string() + ": not a summary (" + e.what() +
                               "); delete its folder to fly the run again");
      }
      runs.push_back(std::move(rec));
    }
  }
  ExperimentPlan concrete = plan;
  for (std::size_t i = 0; i < resolved.size(); ++i) concrete.conditions[i] = resolved[i]->condition;
  const ExperimentTables tables = make_tables(concrete, runs);
  {
    core::StagedOutput staged(out);
    std::ofstream(staged.stage("results.csv")) << tables.csv;
    std::ofstream(staged.stage("results.json")) << tables.json.dump(2) << "\n";
    std::ofstream(staged.stage("table.md")) << tables.markdown;
    staged.commit();
  }
  say(c, "\n" + tables.markdown);
  say(c, "wrote " + out.string() + "/{results.csv,results.json,table.md}");
  if (a.no_plots) return;
  const PlotOutcome plots = plot_experiment(out / "results.json");
  if (plots.drawn) {
    say(c, plots.message);
  } else {
    std::cerr << "thicket: warning: " << plots.message << "\n";
  }
}

}  // namespace thicket::app
