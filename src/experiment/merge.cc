#include "thicket/experiment/merge.h"

#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/experiment/episode_summary.h"
#include "thicket/experiment/run_folders.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

namespace {

bool finished(const fs::path& run_dir) { return fs::exists(run_dir / "summary.json"); }

// A copy of the run folder `from` at `to`, built beside it and renamed into place.
void copy_run(const fs::path& from, const fs::path& to) {
  core::StagedFolder staged(to, "summary.json");
  std::error_code ec;
  fs::copy(from, staged.path(), fs::copy_options::recursive | fs::copy_options::overwrite_existing,
           ec);
  if (ec)
    throw core::InputError(from.string() + ": cannot copy into " + to.string() + " (" +
                           ec.message() + ")");
  staged.commit();
}

}  // namespace

MergeOutcome gather_runs(const fs::path& out, const std::vector<fs::path>& from,
                         const std::vector<ResolvedCondition>& conditions,
                         const std::vector<std::uint64_t>& seeds) {
  std::vector<fs::path> folders;
  for (const auto& f : from) {
    if (!fs::is_directory(f / "runs")) {
      throw core::InputError(f.string() + ": not an experiment folder (no runs/)");
    }
    std::error_code ec;
    if (!fs::equivalent(f, out, ec)) folders.push_back(f);
  }
  // Every record checked first: a folder flown otherwise is refused before anything is copied.
  std::vector<fs::path> checked = folders;
  checked.push_back(out);
  for (const auto& r : conditions) {
    for (const auto& f : checked) {
      const fs::path dir = f / "runs" / r.condition.name;
      if (!fs::is_directory(dir)) continue;
      if (!check_condition(dir, r)) {
        bool holds_runs = false;
        for (auto seed : seeds) holds_runs |= finished(f / run_dir_name(r.condition.name, seed));
        if (holds_runs) {
          throw core::InputError(dir.string() +
                                 ": runs without condition.json (what they were "
                                 "flown with); cannot merge them");
        }
      }
    }
  }
  // A folder with finished runs of other seeds: the merge would leave them out without a word.
  for (const auto& f : folders) {
    const auto other = runs_of_other_seeds(f, conditions, seeds);
    if (!other.empty()) {
      throw core::InputError(f.string() + ": holds " + std::to_string(other.size()) +
                             " finished runs of seeds this merge does not read, first " +
                             other.front() + "; pass the --seeds they were flown with (now " +
                             std::to_string(seeds.size()) + " seeds)");
    }
  }
  // Where each run is: `out`, else the first folder that has it.
  struct Source {
    const ResolvedCondition* condition;
    std::uint64_t seed;
    fs::path dir;  // empty: in `out` already
  };
  std::vector<Source> copies;
  std::vector<std::string> missing;
  MergeOutcome outcome;
  for (const auto& r : conditions) {
    for (auto seed : seeds) {
      const std::string name = run_dir_name(r.condition.name, seed);
      if (finished(out / name)) {
        ++outcome.present;
        continue;
      }
      bool found = false;
      for (const auto& f : folders) {
        if (finished(f / name)) {
          copies.push_back({&r, seed, f / name});
          found = true;
          break;
        }
      }
      if (!found) missing.push_back(name);
    }
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += "\n  " + m;
    throw core::InputError(out.string() + ": " + std::to_string(missing.size()) + " of " +
                           std::to_string(conditions.size() * seeds.size()) +
                           " runs missing (fly their shards again, then merge):" + list);
  }
  // Each summary to copy read and checked against its run first: a damaged one is named where
  // it is, and nothing is copied.
  const auto check_summary = [](const fs::path& p, std::uint64_t seed) {
    const EpisodeSummary s = read_summary(p);
    if (s.seed != seed) {
      throw core::InputError(p.string() + ": the summary of seed " + std::to_string(s.seed) +
                             " in the folder of seed " + std::to_string(seed));
    }
  };
  for (const auto& c : copies) check_summary(c.dir / "summary.json", c.seed);
  for (const auto& r : conditions) {
    const fs::path dir = out / "runs" / r.condition.name;
    fs::create_directories(dir);
    record_condition(dir, r);
  }
  for (const auto& c : copies) {
    const fs::path condition_dir = out / "runs" / c.condition->condition.name;
    const fs::path target = out / run_dir_name(c.condition->condition.name, c.seed);
    clear_unfinished(condition_dir, target);
    copy_run(c.dir, target);
    ++outcome.copied;
  }
  // Every summary read and checked against its run.
  for (const auto& r : conditions) {
    for (auto seed : seeds)
      check_summary(out / run_dir_name(r.condition.name, seed) / "summary.json", seed);
  }
  return outcome;
}

}  // namespace thicket::experiment
