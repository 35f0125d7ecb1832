// The merge of an experiment flown in shards (thicket/experiment/shards.h): every run of the
// plan gathered into one folder, from which the tables are written exactly as after a run on
// one machine (docs/cli.md, "Experiments on many machines").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "thicket/experiment/plan.h"

namespace thicket::experiment {

struct MergeOutcome {
  std::size_t present = 0;  // runs already in `out`
  std::size_t copied = 0;   // runs copied in from the other folders
};

// Gathers into `out` every run of `conditions` x `seeds`: each folder of `from` (shards'
// folders; `out` itself need not be named) must have recorded the same condition and
// configuration as `conditions` wherever it holds that condition (core::InputError naming the
// difference otherwise), and a run found there but not in `out` is copied in (written aside,
// renamed into place; the first folder that has it). A run's summary must name its seed.
// Runs found nowhere: core::InputError listing each by name (runs/<condition>/seed-<n>),
// nothing copied.
MergeOutcome gather_runs(const std::filesystem::path& out,
                         const std::vector<std::filesystem::path>& from,
                         const std::vector<ResolvedCondition>& conditions,
                         const std::vector<std::uint64_t>& seeds);

}  // namespace thicket::experiment
