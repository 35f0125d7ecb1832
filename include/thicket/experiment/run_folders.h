// The folder of `thicket experiment` (docs/cli.md): runs/<condition>/condition.json and
// settings.yml (what the condition's runs were flown with) and runs/<condition>/seed-<n>/ (one
// episode each). An interrupted experiment resumes: finished runs are kept, unfinished ones
// cleared, and a folder flown with another condition or configuration is refused.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "thicket/experiment/plan.h"
#include "thicket/experiment/results.h"
#include "thicket/experiment/shards.h"

namespace thicket::experiment {

// What a condition's runs were flown with (condition.json).
nlohmann::json condition_record(const ResolvedCondition& r);

// Writes `dir`/condition.json and settings.yml, or checks them against an earlier start;
// core::InputError when they differ.
void record_condition(const std::filesystem::path& dir, const ResolvedCondition& r);

// Checks `dir`/condition.json and settings.yml against `r`: false when there are none;
// core::InputError naming the difference when they differ.
bool check_condition(const std::filesystem::path& dir, const ResolvedCondition& r);

// A run folder without summary.json, or with files still staged (a kill while its files were
// renamed into place), was not finished: removes it; and the temporary folders of episodes
// whose process has died.
void clear_unfinished(const std::filesystem::path& condition_dir,
                      const std::filesystem::path& run_dir);

// The runs of `shard` (plan order) not finished in `out` ("" : all of them); core::InputError
// when `out` holds a condition flown otherwise, as flying or merging into it would.
std::vector<PlannedRun> runs_left(const std::filesystem::path& out,
                                  const std::vector<ResolvedCondition>& conditions,
                                  const std::vector<std::uint64_t>& seeds, const Shard& shard);

// runs/<condition>/seed-<n>, relative to the experiment folder.
std::string run_dir_name(const std::string& condition, std::uint64_t seed);

// Finished runs in `out` of a seed outside `seeds` (runs/<condition>/seed-<n>, sorted): the
// folder was flown with more seeds (`thicket experiment --seeds`) than the tables would read.
std::vector<std::string> runs_of_other_seeds(const std::filesystem::path& out,
                                             const std::vector<ResolvedCondition>& conditions,
                                             const std::vector<std::uint64_t>& seeds);

// Every run of `conditions` x `seeds` read from `out` (plan order), summaries parsed once.
std::vector<RunRecord> read_runs(const std::filesystem::path& out,
                                 const std::vector<ResolvedCondition>& conditions,
                                 const std::vector<std::uint64_t>& seeds);

}  // namespace thicket::experiment
