#include "thicket/experiment/run_folders.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/core/process_tag.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

constexpr const char* kSettingsHeader = "# The configuration this condition was flown with.\n";

// Whether `dir` holds a staged file that was never renamed into place (".name.tmp-PID@HOST").
bool holds_staged(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name[0] == '.' && name.find(".tmp-") != std::string::npos) return true;
  }
  return false;
}

// Every leaf of a settings.yml as "a.b.c" -> its value, so that two dumps of one
// configuration compare equal whatever order they list the keys in (a folder flown before the
// dump grouped its sections lists some twice). Nothing for text that is not such YAML, or
// that holds more nodes than bytes (nested aliases: not a dump).
std::optional<std::map<std::string, std::string>> settings_leaves(const std::string& yaml) {
  std::map<std::string, std::string> leaves;
  std::size_t nodes = 0;
  struct TooMany {};
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                        const std::string& key) {
    if (++nodes > yaml.size()) throw TooMany{};
    if (n.IsMap()) {
      for (const auto& kv : n) walk(kv.second, (key.empty() ? "" : key + ".") + kv.first.Scalar());
    } else {
      leaves[key] = YAML::Dump(n);
    }
  };
  try {
    walk(YAML::Load(yaml), "");
  } catch (const YAML::Exception&) {
    return std::nullopt;
  } catch (const TooMany&) {
    return std::nullopt;
  }
  return leaves;
}

}  // namespace

// What a condition's runs were flown with; a folder flown otherwise is not resumed.
json condition_record(const ResolvedCondition& r) {
  json settings = json::array();
  for (const auto& set : r.condition.settings) settings.push_back(set.assignment);
  json record = spec_to_json(r.condition.spec);
  record["name"] = r.condition.name;
  record["settings"] = settings;
  if (!r.illuminations.empty()) record["illuminations"] = r.illuminations;
  return record;
}

bool check_condition(const fs::path& dir, const ResolvedCondition& r) {
  const json record = condition_record(r);
  const fs::path record_path = dir / "condition.json", yaml_path = dir / "settings.yml";
  if (!fs::exists(record_path)) return false;
  {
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
    const auto before_leaves = yaml == r.settings_yaml ? std::nullopt : settings_leaves(yaml);
    if (yaml != r.settings_yaml &&
        !(before_leaves && *before_leaves == settings_leaves(r.settings_yaml))) {
      std::istringstream a(yaml), b(r.settings_yaml);
      std::string la, lb;
      while (std::getline(a, la) && std::getline(b, lb) && la == lb) {
      }
      throw core::InputError(dir.string() + " was flown with another configuration (" +
                             yaml_path.string() + " has '" + la + "', now '" + lb + "')" + fix);
    }
  }
  return true;
}

// Writes runs/<name>/condition.json and settings.yml, or checks them against an earlier start.
// Shards starting at once may both write them: the same bytes, under names of their own.
void record_condition(const fs::path& dir, const ResolvedCondition& r) {
  if (check_condition(dir, r)) return;
  const json record = condition_record(r);
  core::StagedOutput out(dir);
  // settings.yml renamed first: whoever sees condition.json finds settings.yml beside it.
  out.write("settings.yml", kSettingsHeader + r.settings_yaml);
  out.write("condition.json", record.dump(2) + "\n");
  out.commit();
}

// A run folder without summary.json, or with files still staged (a kill while its files were
// renamed into place), was not finished: remove it; and the temporary folders of episodes
// whose process has died (a kill leaves them beside the run folders; only those of this host,
// where that can be told).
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
    std::string tag = name.substr(prefix.size());
    if (tag.size() > 4 && tag.compare(tag.size() - 4, 4, ".old") == 0) tag.resize(tag.size() - 4);
    if (core::tag_owner_gone(tag)) fs::remove_all(entry.path());
  }
}

std::string run_dir_name(const std::string& condition, std::uint64_t seed) {
  return "runs/" + condition + "/seed-" + std::to_string(seed);
}

std::vector<std::string> runs_of_other_seeds(const fs::path& out,
                                             const std::vector<ResolvedCondition>& conditions,
                                             const std::vector<std::uint64_t>& seeds) {
  const std::set<std::uint64_t> wanted(seeds.begin(), seeds.end());
  std::vector<std::string> other;
  for (const auto& r : conditions) {
    const fs::path dir = out / "runs" / r.condition.name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("seed-", 0) != 0 || name.size() == 5 || name.size() > 24 ||
          name.find_first_not_of("0123456789", 5) != std::string::npos ||
          !fs::exists(entry.path() / "summary.json")) {
        continue;
      }
      if (wanted.count(std::stoull(name.substr(5))) == 0) {
        other.push_back(run_dir_name(r.condition.name, std::stoull(name.substr(5))));
      }
    }
  }
  std::sort(other.begin(), other.end());
  return other;
}

std::vector<RunRecord> read_runs(const fs::path& out,
                                 const std::vector<ResolvedCondition>& conditions,
                                 const std::vector<std::uint64_t>& seeds) {
  std::vector<RunRecord> runs;
  for (const auto& r : conditions) {
    for (auto seed : seeds) {
      RunRecord rec;
      rec.condition = r.condition.name;
      rec.seed = seed;
      rec.dir = run_dir_name(r.condition.name, seed);
      rec.summary = read_summary(out / rec.dir / "summary.json");
      runs.push_back(std::move(rec));
    }
  }
  return runs;
}

std::vector<PlannedRun> runs_left(const fs::path& out,
                                  const std::vector<ResolvedCondition>& conditions,
                                  const std::vector<std::uint64_t>& seeds, const Shard& shard) {
  if (!out.empty()) {
    for (const auto& r : conditions) {
      const fs::path dir = out / "runs" / r.condition.name;
      if (fs::is_directory(dir)) check_condition(dir, r);
    }
  }
  std::vector<PlannedRun> left;
  for (const auto& run : plan_runs(conditions, seeds, shard.count)) {
    if (run.shard != shard.index) continue;
    const std::string& name = conditions[run.condition].condition.name;
    if (!out.empty() && fs::exists(out / run_dir_name(name, run.seed) / "summary.json")) continue;
    left.push_back(run);
  }
  return left;
}

}  // namespace thicket::experiment
