#include "thicket/experiment/plan.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/yaml_file.h"
#include "thicket/experiment/episode_forest.h"
#include "thicket/render/illumination.h"

#ifndef THICKET_DATA_DIR
#define THICKET_DATA_DIR "../shared/data"
#endif

namespace thicket::experiment {
namespace {

using core::InputError;

class PlanReader {
 public:
  explicit PlanReader(std::string path) : path_(std::move(path)) {}

  std::string where(const YAML::Node& n) const {
    const auto m = n.Mark();
    return m.line < 0 ? path_ : path_ + ":" + std::to_string(m.line + 1);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key,
                         const std::string& what) const {
    throw InputError(where(n) + ": " + key + ": " + what);
  }

  // Every key of `map` must be one of `known`.
  void check_keys(const YAML::Node& map, const std::string& context,
                  const std::vector<std::string>& known) const {
    if (!map.IsMap()) fail(map, context, "expected a mapping of keys");
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(it->first, key, "unknown key in " + context + " (known: " + list + ")");
      }
    }
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a text value");
    return n.Scalar();
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number, got '" + n.Scalar() + "'");
    }
  }
  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected true or false");
    }
  }
  // Digits only, read exactly (as --seed reads them): a seed beyond 2^53 is not rounded.
  std::uint64_t count(const YAML::Node& n, const std::string& key) const {
    const std::string s = n.IsScalar() ? n.Scalar() : std::string();
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || ec != std::errc() ||
        end != s.data() + s.size()) {
      fail(n, key, "expected a whole number in [0, 18446744073709551615], got '" + s + "'");
    }
    return v;
  }

  // ${NAME} from the environment (THICKET_DATA_DIR defaults to the build's data folder).
  std::string expand(const YAML::Node& n, const std::string& key) const {
    std::string s = text(n, key), out;
    for (std::size_t i = 0; i < s.size();) {
      if (s.compare(i, 2, "${") != 0) {
        out += s[i++];
        continue;
      }
      const std::size_t end = s.find('}', i);
      if (end == std::string::npos) fail(n, key, "unclosed ${ in '" + s + "'");
      const std::string var = s.substr(i + 2, end - i - 2);
      const char* value = std::getenv(var.c_str());
      if (value == nullptr && var == "THICKET_DATA_DIR") value = THICKET_DATA_DIR;
      if (value == nullptr) fail(n, key, "environment variable " + var + " is not set");
      out += value;
      i = end + 1;
    }
    return out;
  }

  // A settings mapping (nested, or dotted keys) as --set assignments; keys are checked later
  // against the configuration schema, with these sources in the message.
  void settings(const YAML::Node& n, const std::string& prefix,
                std::vector<PlanSetting>& out) const {
    if (n.IsMap()) {
      const std::size_t first = out.size();
      for (auto it = n.begin(); it != n.end(); ++it) {
        const std::string k = it->first.as<std::string>();
        settings(it->second, prefix.empty() ? k : prefix + "." + k, out);
      }
      // One key given twice in one mapping, nested and dotted: refused, as --config does.
      if (prefix.empty()) {
        std::map<std::string, std::string> given;
        for (std::size_t i = first; i < out.size(); ++i) {
          const std::string key = out[i].assignment.substr(0, out[i].assignment.find('='));
          if (const auto [at, fresh] = given.emplace(key, out[i].source); !fresh) {
            throw core::InputError(out[i].source + ": " + key + ": given twice (also at " +
                                   at->second + ")");
          }
        }
      }
      return;
    }
    const auto scalar = [&](const YAML::Node& v) {
      const std::string s = expand(v, prefix);
      return v.Tag() == "!" ? core::yaml_quoted(s) : s;  // keep quoted strings strings
    };
    std::string value;
    if (n.IsScalar()) {
      value = scalar(n);
    } else if (n.IsSequence()) {
      for (const auto& item : n) {
        if (!item.IsScalar()) fail(item, prefix, "nested lists");
        value += (value.empty() ? "[" : ", ") + scalar(item);
      }
      value = value.empty() ? "[]" : value + "]";
    } else {
      fail(n, prefix.empty() ? "settings" : prefix, "has no value");
    }
    out.push_back({prefix + "=" + value, where(n)});
  }

  template <typename Mode>
  Mode mode(const YAML::Node& n, const std::string& key) const {
    return parse_mode<Mode>(where(n) + ": " + key, text(n, key));
  }

  // The condition fields of `map` over `c` (defaults first, then each condition).
  void condition_fields(const YAML::Node& map, ExperimentCondition& c, bool named) const {
    std::vector<std::string> keys{
        "scenario",   "perception",     "predictions",   "pose",
        "vehicle",    "world_path",     "stem_map_path", "virtual_obstacles_path",
        "model_path", "depth_examples", "settings"};
    if (named) keys.insert(keys.begin(), {"name", "label"});
    check_keys(map, named ? "a condition" : "defaults", keys);
    EpisodeSpec& s = c.spec;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      const YAML::Node v = it->second;
      if (k == "name") c.name = text(v, k);
      if (k == "label") {
        c.label = text(v, k);
        // One cell of table.md's rows and a plot's legend.
        if (c.label.find_first_of("|\n\r") != std::string::npos) {
          fail(v, k, "one line without '|' (it is a cell of table.md)");
        }
      }
      if (k == "scenario") s.scenario = mode<Scenario>(v, k);
      if (k == "perception") s.perception = mode<PerceptionMode>(v, k);
      if (k == "predictions") s.predictions = mode<Predictions>(v, k);
      if (k == "pose") s.pose = mode<PoseSource>(v, k);
      if (k == "vehicle") s.vehicle = mode<Vehicle>(v, k);
      if (k == "world_path") s.world_path = expand(v, k);
      if (k == "stem_map_path") s.stem_map_path = expand(v, k);
      if (k == "virtual_obstacles_path") s.virtual_obstacles_path = expand(v, k);
      if (k == "model_path") s.model_path = expand(v, k);
      if (k == "depth_examples") s.depth_examples = boolean(v, k);
      if (k == "settings") settings(v, "", c.settings);
    }
  }

 private:
  std::string path_;
};

// A folder name (at most 100 characters: runs/<condition>/seed-<n> stays far below a file
// system's 255).
bool valid_name(const std::string& s) {
  return !s.empty() && s.size() <= 100 && s[0] != '.' &&
         std::all_of(s.begin(), s.end(), [](char ch) {
           return std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '_' ||
                  ch == '-';
         });
}

}  // namespace

Settings ResolvedCondition::settings_of(std::uint64_t seed) const {
  Settings s = settings;
  if (!illuminations.empty()) {  // seed s under the ((s - 1) mod n)-th; seed 0 the last
    const std::size_t n = illuminations.size();
    s.render.illumination = illuminations[seed == 0 ? n - 1 : (seed - 1) % n];
  }
  return s;
}

std::vector<ResolvedCondition> resolve_plan(const ExperimentPlan& plan, const Settings& base,
                                            const std::vector<std::string>& sets) {
  std::vector<ResolvedCondition> out;
  for (const auto& s : sets) {
    if (!plan.illuminations.empty() && s.rfind("render.illumination=", 0) == 0) {
      throw InputError("--set " + s + ": " + plan.path +
                       "'s illuminations set render.illumination per seed");
    }
  }
  for (const auto& cond : plan.conditions) {
    ResolvedCondition r;
    r.condition = cond;
    r.illuminations = plan.illuminations;
    r.settings = base;
    core::ConfigSchema schema;
    describe(schema, r.settings);
    for (const auto& s : cond.settings) schema.set(s.assignment, s.source);
    for (const auto& s : sets) schema.set(s);
    schema.validate();
    r.settings_yaml = schema.dump_yaml();
    const std::string where = plan.path + ": condition " + cond.name + ": ";
    try {
      r.condition.spec = resolve_spec(cond.spec);
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
    check_episode_files(r.condition.spec, where);
    try {
      (void)make_forest(r.settings, r.condition.spec);  // every input read before any flight
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string data_dir() {
  const char* env = std::getenv("THICKET_DATA_DIR");
  return env != nullptr ? env : THICKET_DATA_DIR;
}

ExperimentPlan load_plan(const std::string& path) {
  const YAML::Node root = core::load_yaml_file(path, "plan file");
  const PlanReader r(path);
  try {
    r.check_keys(root, "the plan",
                 {"name", "description", "seeds", "illuminations", "settings", "defaults",
                  "conditions", "comparisons"});
    for (const char* required : {"name", "seeds", "conditions"}) {
      if (!root[required]) throw InputError(path + ": " + required + ": missing (required)");
    }
    ExperimentPlan plan;
    plan.path = path;
    plan.name = r.text(root["name"], "name");
    if (!valid_name(plan.name))
      r.fail(root["name"], "name", "use letters, digits, . _ - (at most 100)");
    if (root["description"]) plan.description = r.text(root["description"], "description");

    ExperimentCondition base;
    if (root["settings"]) r.settings(root["settings"], "", base.settings);
    if (root["defaults"]) r.condition_fields(root["defaults"], base, false);

    const YAML::Node seeds = root["seeds"];
    if (seeds.IsSequence()) {
      for (const auto& s : seeds) plan.seeds.push_back(r.count(s, "seeds"));
      std::set<std::uint64_t> unique(plan.seeds.begin(), plan.seeds.end());
      if (unique.size() != plan.seeds.size()) r.fail(seeds, "seeds", "a seed is repeated");
    } else {
      const std::uint64_t n = r.count(seeds, "seeds");
      if (n < 1 || n > 1000) r.fail(seeds, "seeds", "a count must be in [1, 1000]");
      for (std::uint64_t s = 1; s <= n; ++s) plan.seeds.push_back(s);
    }
    if (plan.seeds.empty()) r.fail(seeds, "seeds", "no seeds");
    if (const YAML::Node lights = root["illuminations"]) {
      if (!lights.IsSequence() || lights.size() == 0) {
        r.fail(lights, "illuminations", "expected a list of illumination presets");
      }
      const auto& known = render::illumination_names();
      for (const auto& l : lights) {
        const std::string name = r.text(l, "illuminations");
        if (std::find(known.begin(), known.end(), name) == known.end()) {
          std::string list;
          for (const auto& k : known) list += (list.empty() ? "" : "|") + k;
          r.fail(l, "illuminations", "'" + name + "' is not one of " + list);
        }
        plan.illuminations.push_back(name);
      }
    }

    const YAML::Node conditions = root["conditions"];
    if (!conditions.IsSequence() || conditions.size() == 0) {
      r.fail(conditions, "conditions", "expected a list of conditions");
    }
    std::set<std::string> names;
    for (const auto& node : conditions) {
      ExperimentCondition c = base;
      r.condition_fields(node, c, true);
      if (!node["name"]) r.fail(node, "name", "missing (every condition needs one)");
      if (!valid_name(c.name))
        r.fail(node["name"], "name", "use letters, digits, . _ - (at most 100)");
      if (!names.insert(c.name).second) r.fail(node["name"], "name", c.name + " is repeated");
      if (c.label.empty()) c.label = c.name;
      for (const auto& set : c.settings) {
        if (!plan.illuminations.empty() && set.assignment.rfind("render.illumination=", 0) == 0) {
          throw InputError(set.source +
                           ": render.illumination: the plan's illuminations set it "
                           "per seed (condition " +
                           c.name + ")");
        }
      }
      plan.conditions.push_back(std::move(c));
    }
    if (const YAML::Node cmp = root["comparisons"]) {
      if (!cmp.IsSequence()) r.fail(cmp, "comparisons", "expected a list of {a: NAME, b: NAME}");
      for (const auto& node : cmp) {
        r.check_keys(node, "a comparison", {"a", "b"});
        PlanComparison pc;
        for (const char* side : {"a", "b"}) {
          if (!node[side]) r.fail(node, side, "missing (a comparison names two conditions)");
          const std::string name = r.text(node[side], side);
          if (!names.count(name))
            r.fail(node[side], side, name + " is not a condition of the plan");
          (side[0] == 'a' ? pc.a : pc.b) = name;
        }
        if (pc.a == pc.b) r.fail(node, "b", "a condition compared with itself");
        plan.comparisons.push_back(pc);
      }
    }
    return plan;
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace thicket::experiment
