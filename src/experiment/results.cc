#include "thicket/experiment/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/experiment/statistics.h"

namespace thicket::experiment {
namespace {

using nlohmann::json;

constexpr double kConfidence = 0.95;

json interval_of(const Interval& i, double scale = 1.0) {
  return interval_json(i.estimate * scale, i.lower * scale, i.upper * scale);
}

// Keys of nested objects joined with '.', in the summary's (sorted) order.
void flatten(const json& j, const std::string& prefix,
             std::vector<std::pair<std::string, json>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, out);
    } else {
      out.emplace_back(key, *it);
    }
  }
}

std::string csv_field(const json& v) {
  std::string s = v.is_string() ? v.get<std::string>() : v.is_null() ? "" : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string bound(const json& v, const char* format) {
  if (v.is_null()) return "inf";
  return fmt(format, v.get<double>());
}

// "96.6 % [94.1, 98.0]" (percentages) or "137 m [60, 400]".
std::string with_interval(const json& i, const char* format, const std::string& unit) {
  if (i["estimate"].is_null()) return "-";
  std::string lower = i["lower"].is_null() ? "-inf" : bound(i["lower"], format);
  return fmt(format, i["estimate"].get<double>()) + unit + " [" + lower + ", " +
         bound(i["upper"], format) + "]";
}

// Interventions of two conditions over the seeds both flew: counts, distances, rates with
// Garwood's interval, the exact conditional test and its verdict.
json compare_conditions(const PlanComparison& c, const std::vector<RunRecord>& runs) {
  std::map<std::uint64_t, const RunRecord*> a, b;
  for (const auto& r : runs) {
    if (r.condition == c.a) a[r.seed] = &r;
    if (r.condition == c.b) b[r.seed] = &r;
  }
  long na = 0, nb = 0;
  double da = 0, db = 0;
  json seeds = json::array();
  for (const auto& [seed, ra] : a) {
    const auto it = b.find(seed);
    if (it == b.end()) continue;
    seeds.push_back(seed);
    na += ra->summary.interventions;
    da += ra->summary.progress_m;
    nb += it->second->summary.interventions;
    db += it->second->summary.progress_m;
  }
  json out = {{"a", c.a},
              {"b", c.b},
              {"seeds", seeds},
              {"interventions_a", na},
              {"interventions_b", nb},
              {"distance_a_m", da},
              {"distance_b_m", db}};
  if (da > 0 && db > 0) {
    out["interventions_per_km_a"] = interval_of(poisson_interval(na, kConfidence), 1000.0 / da);
    out["interventions_per_km_b"] = interval_of(poisson_interval(nb, kConfidence), 1000.0 / db);
    const double p = conditional_binomial_p(na, da, nb, db);
    out["p_value"] = p;
    out["verdict"] = p >= 0.05 ? "undecided" : na / da < nb / db ? c.a + " fewer" : c.b + " fewer";
  } else {
    out["p_value"] = nullptr;
    out["verdict"] = "undecided";
  }
  return out;
}

}  // namespace

json interval_json(double estimate, double lower, double upper) {
  const auto value = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {{"estimate", value(estimate)}, {"lower", value(lower)}, {"upper", value(upper)}};
}

json aggregate_condition(const ResolvedCondition& rc, const std::vector<RunRecord>& runs) {
  const ExperimentCondition& c = rc.condition;
  double distance = 0, path = 0, away_s = 0, longest_away_s = 0;
  long interventions = 0;
  std::vector<double> per_run_distance, per_run_avoided, realtime, replan_p50, replan_p99;
  std::map<std::string, std::pair<long, long>> trees;  // class -> (avoided, encountered)
  FailureCounts failures;
  json seeds = json::array();
  for (const auto& r : runs) {
    const EpisodeSummary& m = r.summary;
    seeds.push_back(r.seed);
    distance += m.progress_m;
    path += m.path_m;
    away_s += m.heading_away_s;
    longest_away_s = std::max(longest_away_s, m.longest_heading_away_s);
    per_run_distance.push_back(m.progress_m);
    interventions += m.interventions;
    trees["trees"].first += m.trees_avoided;
    trees["trees"].second += m.trees_encountered;
    trees["large_trees"].first += m.large_trees_avoided;
    trees["large_trees"].second += m.large_trees_encountered;
    trees["small_trees"].first += m.small_trees_avoided;
    trees["small_trees"].second += m.small_trees_encountered;
    per_run_avoided.push_back(m.trees_avoided_pct);
    for (const auto k : kFailureKinds) failures[k] += m.failures[k];
    realtime.push_back(m.realtime_factor);
    replan_p50.push_back(m.replan_ms_p50);
    replan_p99.push_back(m.replan_ms_p99);
  }
  json a;
  a["name"] = c.name;
  a["label"] = c.label;
  a["spec"] = spec_to_json(c.spec);
  a["speed_m_s"] = rc.settings.stack.pursuit.max_speed_m_s;
  a["distance_m"] = rc.settings.flight.distance_m;
  a["runs"] = runs.size();
  a["seeds"] = seeds;
  a["total_distance_m"] = distance;  // progress along the goal direction
  a["total_path_m"] = path;
  a["progress_share_pct"] = path > 0 ? 100.0 * distance / path : 0.0;
  a["heading_away_s"] = away_s;
  a["longest_heading_away_s"] = longest_away_s;
  a["distance_per_run_m"] = interval_of(mean_interval(per_run_distance, kConfidence));
  a["interventions"] = interventions;
  a["mean_distance_between_interventions_m"] =
      interval_of(distance_between_events(distance, interventions, kConfidence));
  const auto per_km_of = [](long count, double distance_m) {
    Interval per_km = poisson_interval(count, kConfidence);
    const double km = distance_m / 1000.0;
    per_km.estimate = km > 0 ? per_km.estimate / km : 0.0;
    per_km.lower = km > 0 ? per_km.lower / km : 0.0;
    per_km.upper = km > 0 ? per_km.upper / km : 0.0;
    return interval_of(per_km);
  };
  a["interventions_per_km"] = per_km_of(interventions, distance);
  if (!rc.illuminations.empty()) {  // the plan flies them in turn: each one's share
    json by = json::object();
    for (const auto& name : rc.illuminations) {
      long n = 0;
      double d = 0;
      for (const auto& r : runs) {
        if (r.summary.illumination != name) continue;
        n += r.summary.interventions;
        d += r.summary.progress_m;
      }
      by[name] = {
          {"interventions", n}, {"distance_m", d}, {"interventions_per_km", per_km_of(n, d)}};
    }
    a["by_illumination"] = by;
  }
  for (const auto& [cls, counts] : trees) {
    a[cls + "_encountered"] = counts.second;
    a[cls + "_avoided"] = counts.first;
    a[cls + "_avoided_pct"] =
        interval_of(wilson_interval(counts.first, counts.second, kConfidence), 100.0);
  }
  Interval per_run = mean_interval(per_run_avoided, kConfidence);
  per_run.lower = std::max(per_run.lower, 0.0);  // a share: the t interval clipped to [0, 100]
  per_run.upper = std::min(per_run.upper, 100.0);
  a["trees_avoided_pct_per_run"] = interval_of(per_run);
  const long failed = failures.total();
  json f = json::object(), fp = json::object();
  for (const auto k : kFailureKinds) {
    f[sim::failure_name(k)] = failures[k];
    fp[sim::failure_name(k)] = failed > 0 ? json(100.0 * failures[k] / failed) : json(nullptr);
  }
  a["failures"] = f;
  a["failures_pct"] = fp;
  a["timing"] = {{"realtime_factor", interval_of(mean_interval(realtime, kConfidence))},
                 {"replan_ms_p50", interval_of(mean_interval(replan_p50, kConfidence))},
                 {"replan_ms_p99", interval_of(mean_interval(replan_p99, kConfidence))}};
  return a;
}

ExperimentTables make_tables(const ExperimentPlan& plan,
                             const std::vector<ResolvedCondition>& resolved,
                             const std::vector<RunRecord>& runs) {
  ExperimentTables t;
  // results.json
  json conditions = json::array(), run_list = json::array();
  for (const auto& rc : resolved) {
    const ExperimentCondition& c = rc.condition;
    std::vector<RunRecord> mine;
    for (const auto& r : runs) {
      if (r.condition == c.name) mine.push_back(r);
    }
    json a = aggregate_condition(rc, mine);
    json settings = json::array();
    for (const auto& s : c.settings) settings.push_back(s.assignment);
    a["settings"] = settings;
    conditions.push_back(a);
  }
  for (const auto& r : runs) {
    run_list.push_back({{"condition", r.condition},
                        {"seed", r.seed},
                        {"dir", r.dir},
                        {"summary", to_json(r.summary)}});
  }
  json plan_json = {{"name", plan.name}, {"description", plan.description}, {"seeds", plan.seeds}};
  if (!plan.illuminations.empty()) plan_json["illuminations"] = plan.illuminations;
  t.json = {{"plan", plan_json},
            {"confidence", kConfidence},
            {"conditions", conditions},
            {"runs", run_list}};
  json comparisons = json::array();
  for (const auto& c : plan.comparisons) comparisons.push_back(compare_conditions(c, runs));
  if (!comparisons.empty()) t.json["comparisons"] = comparisons;

  // results.csv: the preferred keys first, then the rest of every summary's keys, sorted.
  static const std::vector<std::string> preferred{"progress_m",
                                                  "path_m",
                                                  "time_s",
                                                  "interventions",
                                                  "interventions_per_km",
                                                  "mean_distance_between_interventions_m",
                                                  "trees_encountered",
                                                  "trees_avoided",
                                                  "trees_avoided_pct",
                                                  "large_trees_encountered",
                                                  "large_trees_avoided",
                                                  "large_trees_avoided_pct",
                                                  "small_trees_encountered",
                                                  "small_trees_avoided",
                                                  "small_trees_avoided_pct",
                                                  "failures.large_tree",
                                                  "failures.thin_tree",
                                                  "failures.foliage",
                                                  "failures.narrow_fov",
                                                  "realtime_factor",
                                                  "replan_ms_p50",
                                                  "replan_ms_p99",
                                                  "perception_ms_p50",
                                                  "perception_ms_p99"};
  std::vector<std::vector<std::pair<std::string, json>>> flat(runs.size());
  std::vector<std::string> keys, rest{"seed"};  // the summary's seed is the seed column
  for (std::size_t i = 0; i < runs.size(); ++i) flatten(to_json(runs[i].summary), "", flat[i]);
  for (const auto& k : preferred) {
    for (const auto& f : flat) {
      if (std::any_of(f.begin(), f.end(), [&](const auto& kv) { return kv.first == k; })) {
        keys.push_back(k);
        break;
      }
    }
  }
  for (const auto& f : flat) {
    for (const auto& kv : f) {
      if (std::find(keys.begin(), keys.end(), kv.first) == keys.end() &&
          std::find(rest.begin(), rest.end(), kv.first) == rest.end()) {
        rest.push_back(kv.first);
      }
    }
  }
  std::sort(rest.begin() + 1, rest.end());
  keys.insert(keys.end(), rest.begin() + 1, rest.end());
  std::ostringstream csv;
  csv << "condition,seed";
  for (const auto& k : keys) csv << "," << k;
  csv << "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    csv << csv_field(runs[i].condition) << "," << runs[i].seed;
    for (const auto& k : keys) {
      const auto it = std::find_if(flat[i].begin(), flat[i].end(),
                                   [&](const auto& kv) { return kv.first == k; });
      csv << "," << (it == flat[i].end() ? "" : csv_field(it->second));
    }
    csv << "\n";
  }
  t.csv = csv.str();

  // table.md: conditions side by side, as the paper's table.
  std::ostringstream md;
  md << "# Experiment " << plan.name << "\n\n";
  if (!plan.description.empty()) md << plan.description << "\n\n";
  md << "Plan `" << plan.path << "`, seeds";
  for (auto s : plan.seeds) md << " " << s;
  md << ". In brackets: 95 % confidence intervals (trees avoided: Wilson score interval on the "
        "counts pooled over runs; mean distance between interventions: total distance / "
        "(interventions + 1), interval from Garwood's exact Poisson interval on the count; "
        "per-run means: Student t).\n\n";
  md << "| |";
  for (const auto& a : conditions) md << " " << a["label"].get<std::string>() << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < conditions.size(); ++i) md << "---|";
  md << "\n";
  const auto row = [&](const std::string& title,
                       const std::function<std::string(const json&)>& cell) {
    md << "| " << title << " |";
    for (const auto& a : conditions) md << " " << cell(a) << " |";
    md << "\n";
  };
  row("Progress toward the goal", [](const json& a) {
    return fmt("%.0f m", a["total_distance_m"].get<double>()) + " (" +
           std::to_string(a["runs"].get<int>()) + (a["runs"].get<int>() == 1 ? " run)" : " runs)");
  });
  row("Path flown (progress share)", [](const json& a) {
    return fmt("%.0f m", a["total_path_m"].get<double>()) +
           fmt(" (%.1f %%)", a["progress_share_pct"].get<double>());
  });
  row("Heading away from the goal (longest stretch)", [](const json& a) {
    return fmt("%.1f s", a["heading_away_s"].get<double>()) +
           fmt(" (%.1f s)", a["longest_heading_away_s"].get<double>());
  });
  row("**Interventions per km**", [](const json& a) {
    return with_interval(a["interventions_per_km"], "%.2f", "") + " (" +
           std::to_string(a["interventions"].get<long>()) + ")";
  });
  const auto trees_cell = [](const std::string& cls) {
    return [cls](const json& a) {
      return with_interval(a[cls + "_avoided_pct"], "%.1f", " %") + " (" +
             std::to_string(a[cls + "_avoided"].get<long>()) + "/" +
             std::to_string(a[cls + "_encountered"].get<long>()) + ")";
    };
  };
  row("Large trees avoided", trees_cell("large_trees"));
  row("Small trees avoided", trees_cell("small_trees"));
  row("**Overall accuracy**", trees_cell("trees"));
  row("Mean distance between interventions", [](const json& a) {
    return with_interval(a["mean_distance_between_interventions_m"], "%.0f", " m") + " (" +
           std::to_string(a["interventions"].get<long>()) + " interventions)";
  });
  row("Trees avoided per run (mean)",
      [](const json& a) { return with_interval(a["trees_avoided_pct_per_run"], "%.1f", " %"); });
  static const std::map<std::string, std::string> titles{{"large_tree", "Failures: large tree"},
                                                         {"thin_tree", "Failures: thin tree"},
                                                         {"foliage", "Failures: foliage, branch"},
                                                         {"narrow_fov", "Failures: narrow FOV"},
                                                         {"lost", "Failures: lost (no progress)"}};
  for (const auto k : kFailureKinds) {
    const std::string type = sim::failure_name(k);
    row(titles.at(type), [type](const json& a) {
      const json& pct = a["failures_pct"][type];
      return std::to_string(a["failures"][type].get<long>()) +
             (pct.is_null() ? "" : fmt(" (%.0f %%)", pct.get<double>()));
    });
  }
  if (!resolved.empty()) {
    for (const auto& name : resolved.front().illuminations) {
      row("Interventions per km, " + name, [name](const json& a) {
        const json& b = a["by_illumination"][name];
        return with_interval(b["interventions_per_km"], "%.2f", "") + " (" +
               std::to_string(b["interventions"].get<long>()) +
               fmt(" in %.0f m)", b["distance_m"].get<double>());
      });
    }
  }
  row("Realtime factor (mean)",
      [](const json& a) { return with_interval(a["timing"]["realtime_factor"], "%.1f", ""); });
  if (!comparisons.empty()) {
    md << "\nPaired comparisons: interventions per km over the seeds both conditions flew "
          "(95 % Garwood intervals), exact conditional test of the two counts given their sum "
          "(binomial with the share of distance; two-sided):\n\n"
          "| A | B | seeds | A per km (count) | B per km (count) | p | verdict |\n"
          "|---|---|---|---|---|---|---|\n";
    std::map<std::string, std::string> label;
    for (const auto& rc : resolved) label[rc.condition.name] = rc.condition.label;
    for (const auto& c : comparisons) {
      md << "| " << label[c["a"].get<std::string>()] << " | " << label[c["b"].get<std::string>()]
         << " | " << c["seeds"].size() << " | ";
      for (const char* side : {"a", "b"}) {
        const std::string key = std::string("interventions_per_km_") + side;
        md << (c.contains(key) ? with_interval(c[key], "%.2f", "") : std::string("-")) << " ("
           << c[std::string("interventions_") + side].get<long>() << " in "
           << fmt("%.0f m", c[std::string("distance_") + side + "_m"].get<double>()) << ") | ";
      }
      md << (c["p_value"].is_null() ? std::string("-") : fmt("%.3g", c["p_value"].get<double>()))
         << " | " << c["verdict"].get<std::string>() << " |\n";
    }
  }
  md << "\nConditions:\n\n";
  for (const auto& rc : resolved) {
    const ExperimentCondition& c = rc.condition;
    const auto& s = c.spec;
    const Settings& set = rc.settings;
    md << "- " << c.label << " (`" << c.name << "`): " << mode_name(s.perception);
    if (depth_mode(s.perception)) {
      md << ", " << mode_name(s.predictions) << " predictions";
    }
    md << ", pose " << mode_name(s.pose) << ", " << mode_name(s.vehicle) << ", "
       << fmt("%g m/s", set.stack.pursuit.max_speed_m_s) << ", "
       << fmt("%g m", set.flight.distance_m) << " per run, ";
    if (!s.stem_map_path.empty()) {
      md << "stem map " << s.stem_map_path;
    } else if (!s.world_path.empty()) {
      md << "world " << s.world_path;
    } else {
      md << fmt("generated forest, one tree per %.0f m^2", 1.0 / set.generator.density_per_m2);
    }
    if (s.scenario != Scenario::kNone) md << ", scenario " << mode_name(s.scenario);
    if (set.depth.budget_ms > 0) md << fmt(", feature budget %g ms", set.depth.budget_ms);
    if (rc.illuminations.empty()) {
      md << ", illumination " << set.render.illumination;
    } else {
      md << ", illuminations in turn over the seeds:";
      for (const auto& name : rc.illuminations)
        md << (name == rc.illuminations.front() ? " " : ", ") << name;
    }
    for (const auto& a : c.settings) md << ", `" << a.assignment << "`";
    md << "\n";
  }
  t.markdown = md.str();
  return t;
}

}  // namespace thicket::experiment
