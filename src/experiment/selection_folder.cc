#include "thicket/experiment/selection_folder.h"

#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/perception/feature_selection.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string fmt(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace

std::vector<GroupCost> read_costs(const fs::path& path, const fs::path& data,
                                  const DatasetManifest& m) {
  std::ifstream in(path);
  if (!in) {
    throw core::InputError(path.string() +
                           ": no feature costs; run `thicket features time --data " +
                           data.string() + "` first (or pass --costs FILE)");
  }
  std::vector<GroupCost> out;
  try {
    const json j = json::parse(in);
    if (j.at("kind").get<std::string>() != "thicket-feature-costs") {
      throw core::InputError(path.string() + ": not a feature cost file (kind)");
    }
    if (j.at("format_version").get<int>() != kCostsVersion) {
      throw core::InputError(path.string() + ": format version " +
                             std::to_string(j.at("format_version").get<int>()) +
                             ", this thicket reads " + std::to_string(kCostsVersion));
    }
    for (const auto& g : m.groups) {
      const json* found = nullptr;
      for (const auto& e : j.at("groups")) {
        if (e.at("name").get<std::string>() == g.name) found = &e;
      }
      if (!found) {
        throw core::InputError(path.string() + ": no cost of group " + g.name +
                               "; run `thicket features time --data " + data.string() + "`");
      }
      GroupCost c{g.name, found->at("dims").get<int>(), found->at("median_ms").get<double>()};
      if (c.dims != g.dims) {
        throw core::InputError(path.string() + ": group " + g.name + " was timed with " +
                               std::to_string(c.dims) + " features, the set has " +
                               std::to_string(g.dims) + "; time it again");
      }
      if (!(c.median_ms > 0.0)) {
        throw core::InputError(path.string() + ": cost of group " + g.name + " must be > 0");
      }
      out.push_back(c);
    }
  } catch (const json::exception& e) {
    throw core::InputError(path.string() + ": malformed cost file (" + e.what() + ")");
  }
  return out;
}

PrefixChoice choose_prefix(const std::string& selection_dir, double budget_ms) {
  const fs::path path = fs::path(selection_dir) / "sequence.json";
  std::ifstream in(path);
  if (!in) {
    throw core::InputError(path.string() +
                           ": cannot open (is it a folder from `thicket features select`?)");
  }
  PrefixChoice out;
  try {
    const json j = json::parse(in);
    if (j.at("kind").get<std::string>() != "thicket-feature-sequence" ||
        j.at("format_version").get<int>() != kSequenceVersion) {
      throw core::InputError(path.string() + ": not a feature sequence of format version " +
                             std::to_string(kSequenceVersion));
    }
    const auto& steps = j.at("steps");
    if (steps.empty()) throw core::InputError(path.string() + ": no steps");
    std::vector<double> cumulative;
    for (const auto& s : steps) cumulative.push_back(s.at("cumulative_ms").get<double>());
    const int k = budget_ms <= 0.0 ? static_cast<int>(cumulative.size())
                                   : perception::longest_prefix_within(cumulative, budget_ms);
    if (k == 0) {
      throw core::InputError("budget " + fmt(budget_ms, 2) +
                             " ms is below the cost of the first "
                             "group (" +
                             steps[0].at("group").get<std::string>() + ", " +
                             fmt(cumulative[0], 2) + " ms per frame in " + path.string() + ")");
    }
    const auto& step = steps[static_cast<std::size_t>(k - 1)];
    out.prefix = k;
    out.cumulative_ms = cumulative[static_cast<std::size_t>(k - 1)];
    out.groups = step.at("groups").get<std::vector<std::string>>();
    out.model_path = (fs::path(selection_dir) / step.at("model").get<std::string>()).string();
  } catch (const json::exception& e) {
    throw core::InputError(path.string() + ": malformed sequence (" + e.what() + ")");
  }
  return out;
}

}  // namespace thicket::experiment
