#include "thicket/planning/trajectory_library.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/core/yaml_file.h"

namespace thicket::planning {

namespace {

constexpr int kFormatVersion = 1;

// Value i of n evenly spaced in [-max, max] (0 when n == 1).
double level(int i, int n, double max) { return n <= 1 ? 0.0 : -max + 2.0 * max * i / (n - 1); }

// Horizontal state after flying s_m along a path of constant curvature k from (x, y, yaw).
void advance(double k, double s_m, double& x, double& y, double& yaw) {
  if (std::abs(k) < 1e-12) {
    x += s_m * std::cos(yaw);
    y += s_m * std::sin(yaw);
  } else {
    const double yaw1 = yaw + k * s_m;
    x += (std::sin(yaw1) - std::sin(yaw)) / k;
    y -= (std::cos(yaw1) - std::cos(yaw)) / k;
    yaw = yaw1;
  }
}

Trajectory roll_out(const std::vector<double>& rates, double climb_m_s,
                    const TrajectoryLibraryOptions& o) {
  Trajectory t;
  t.turn_rates_rad_s = rates;
  t.climb_rate_m_s = climb_m_s;
  const int segments = static_cast<int>(rates.size());
  const double seg_len = o.length_m / segments;
  const int n = std::max(1, static_cast<int>(std::ceil(o.length_m / o.sample_step_m - 1e-9)));
  t.samples.reserve(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const double s = o.length_m * i / n;
    double x = 0, y = 0, yaw = 0, done = 0;
    for (int j = 0; j < segments && done < s; ++j) {
      const double ds = std::min(seg_len, s - done);
      advance(rates[static_cast<std::size_t>(j)] / o.speed_m_s, ds, x, y, yaw);
      done += ds;
    }
    t.samples.push_back({core::Vec3(x, y, climb_m_s * s / o.speed_m_s), yaw, s});
  }
  return t;
}

// Positions at metric_samples points evenly spaced over [0, length].
std::vector<core::Vec3> metric_points(const Trajectory& t, double length, int m) {
  std::vector<core::Vec3> out(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j)
    out[static_cast<std::size_t>(j)] = t.position_at(length * j / (m - 1));
  return out;
}

double trapezoid_distance(const std::vector<core::Vec3>& a, const std::vector<core::Vec3>& b,
                          double length) {
  const std::size_t m = a.size();
  double sum = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const double d = (a[j] - b[j]).norm();
    sum += (j == 0 || j + 1 == m) ? 0.5 * d : d;
  }
  return sum * length / static_cast<double>(m - 1);
}

}  // namespace

long long TrajectoryLibraryOptions::candidate_count() const {
  long long n = 1;
  for (int i = 0; i < segments; ++i) {
    n *= turn_rate_values;
    if (n > 100000000LL) return n;  // far beyond any sensible library
  }
  return three_d ? n * climb_rate_values : n;
}

void describe(core::ConfigSchema& s, const std::string& p, TrajectoryLibraryOptions& o) {
  s.add(p + ".turn_rate_values", &o.turn_rate_values, "",
        "turn rates per segment, evenly spaced in [-max_turn_rate, max_turn_rate]")
      .min(1)
      .max(50);
  s.add(p + ".segments", &o.segments, "", "pieces of constant turn rate, of equal length")
      .min(1)
      .max(10);
  s.add(p + ".length_m", &o.length_m, "m", "arc length of every trajectory (the horizon)")
      .min(0, true)
      .max(100);
  s.add(p + ".speed_m_s", &o.speed_m_s, "m/s",
        "constant speed of the model (curvature = turn rate / speed)")
      .min(0, true);
  s.add(p + ".max_turn_rate_rad_s", &o.max_turn_rate_rad_s, "rad/s", "bound of the turn rate")
      .min(0);
  s.add(p + ".select", &o.select, "", "trajectories kept by maximum dispersion").min(1);
  s.add(p + ".sample_step_m", &o.sample_step_m, "m", "arc-length spacing of the stored samples")
      .min(0.001)
      .max(10);
  s.add(p + ".metric_samples", &o.metric_samples, "",
        "points along the arc length for the path distance (area between paths)")
      .min(2)
      .max(1000);
  s.add(p + ".three_d", &o.three_d, "", "also vary a constant climb rate per candidate");
  s.add(p + ".climb_rate_values", &o.climb_rate_values, "",
        "climb rates evenly spaced in [-max_climb_rate, max_climb_rate] (three_d)")
      .min(1)
      .max(20);
  s.add(p + ".max_climb_rate_m_s", &o.max_climb_rate_m_s, "m/s",
        "bound of the climb rate (three_d)")
      .min(0);
  s.check(p + ".select", "must be <= candidates (turn_rate_values^segments)",
          [&o] { return o.select <= o.candidate_count(); });
  s.check(p + ".segments", "turn_rate_values^segments must be at most 1000000",
          [&o] { return o.candidate_count() <= 1000000; });
}

std::vector<Trajectory> roll_out_candidates(const TrajectoryLibraryOptions& o) {
  TrajectoryLibraryOptions rules = o;
  rules.select = 1;  // the roll-out keeps every candidate: select is build()'s
  core::validate(rules, "planning.library");
  const long long count = o.candidate_count();
  const int climbs = o.three_d ? std::max(1, o.climb_rate_values) : 1;
  const long long per_climb = count / climbs;
  std::vector<Trajectory> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int c = 0; c < climbs; ++c) {
    const double climb = o.three_d ? level(c, climbs, o.max_climb_rate_m_s) : 0.0;
    for (long long i = 0; i < per_climb; ++i) {
      std::vector<double> rates(static_cast<std::size_t>(o.segments));
      long long rest = i;
      for (int j = o.segments - 1; j >= 0; --j) {
        rates[static_cast<std::size_t>(j)] = level(static_cast<int>(rest % o.turn_rate_values),
                                                   o.turn_rate_values, o.max_turn_rate_rad_s);
        rest /= o.turn_rate_values;
      }
      Trajectory t = roll_out(rates, climb, o);
      t.candidate = static_cast<int>(out.size());
      out.push_back(std::move(t));
    }
  }
  return out;
}

double path_distance(const Trajectory& a, const Trajectory& b, int metric_samples) {
  const double length = std::min(a.length_m(), b.length_m());
  const int m = std::max(2, metric_samples);
  return trapezoid_distance(metric_points(a, length, m), metric_points(b, length, m), length);
}

DispersionSelection select_max_dispersion(const std::vector<Trajectory>& candidates, int count,
                                          int metric_samples) {
  DispersionSelection sel;
  if (candidates.empty() || count < 1) return sel;
  const int m = std::max(2, metric_samples);
  double length = std::numeric_limits<double>::infinity();
  for (const Trajectory& t : candidates) length = std::min(length, t.length_m());
  std::vector<std::vector<core::Vec3>> pts;
  pts.reserve(candidates.size());
  for (const Trajectory& t : candidates) pts.push_back(metric_points(t, length, m));

  // The straight path of the same length from the common start.
  std::vector<core::Vec3> straight(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) straight[static_cast<std::size_t>(j)] = {length * j / (m - 1), 0, 0};

  const std::size_t n = candidates.size();
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::vector<bool> taken(n, false);
  int pick = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double d = trapezoid_distance(pts[i], straight, length);
    if (d < best) best = d, pick = static_cast<int>(i);
  }
  const std::size_t want = std::min(n, static_cast<std::size_t>(count));
  while (sel.picked.size() < want) {
    sel.picked.push_back(pick);
    taken[static_cast<std::size_t>(pick)] = true;
    const auto& p = pts[static_cast<std::size_t>(pick)];
    double farthest = -1;
    int next = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (!taken[i])
        nearest[i] = std::min(nearest[i], trapezoid_distance(pts[i], p, length));
      else
        nearest[i] = 0;
      if (!taken[i] && nearest[i] > farthest) farthest = nearest[i], next = static_cast<int>(i);
    }
    sel.dispersion.push_back(next < 0 ? 0.0 : farthest);
    if (next < 0) break;
    pick = next;
  }
  return sel;
}

TrajectoryLibrary::TrajectoryLibrary(std::vector<Trajectory> trajectories,
                                     std::vector<double> dispersion,
                                     const TrajectoryLibraryOptions& opts)
    : trajectories_(std::move(trajectories)), dispersion_(std::move(dispersion)), opts_(opts) {}

TrajectoryLibrary TrajectoryLibrary::build(const TrajectoryLibraryOptions& opts) {
  core::validate(opts, "planning.library");
  std::vector<Trajectory> candidates = roll_out_candidates(opts);
  DispersionSelection sel = select_max_dispersion(candidates, opts.select, opts.metric_samples);
  std::vector<Trajectory> kept;
  kept.reserve(sel.picked.size());
  for (int i : sel.picked) kept.push_back(std::move(candidates[static_cast<std::size_t>(i)]));
  return TrajectoryLibrary(std::move(kept), std::move(sel.dispersion), opts);
}

void TrajectoryLibrary::write_yaml(const std::string& path) const {
  {
    std::ostringstream out;
    TrajectoryLibraryOptions copy = opts_;  // the schema binds mutable references
    core::ConfigSchema schema;
    describe(schema, "options", copy);
    out << "# thicket trajectory library: trajectories in the start frame (x forward, y left,\n"
           "# z up), each with its turn rate per segment, its climb rate and its samples\n"
           "# [x_m, y_m, z_m, yaw_rad, s_m] every options.sample_step_m of arc length s_m;\n"
           "# dispersion_m2"
           "# is the dispersion (area between paths) after each pick, in pick order.\n";
    out << "format: " << kFormatVersion << "\n";
    out << schema.dump_yaml();
    out << std::setprecision(9);
    out << "dispersion_m2: [";
    for (std::size_t i = 0; i < dispersion_.size(); ++i) out << (i ? ", " : "") << dispersion_[i];
    out << "]\ntrajectories:\n";
    for (const Trajectory& t : trajectories_) {
      out << "  - candidate: " << t.candidate << "\n    turn_rates_rad_s: [";
      for (std::size_t i = 0; i < t.turn_rates_rad_s.size(); ++i) {
        out << (i ? ", " : "") << t.turn_rates_rad_s[i];
      }
      out << "]\n    climb_rate_m_s: " << t.climb_rate_m_s << "\n    samples:\n";
      for (const TrajectorySample& q : t.samples) {
        out << "      - [" << q.p.x() << ", " << q.p.y() << ", " << q.p.z() << ", " << q.yaw_rad
            << ", " << q.s_m << "]\n";
      }
    }
    core::write_file(path, out.str());
  }
}

TrajectoryLibrary TrajectoryLibrary::read_yaml(const std::string& path) {
  // Not const: a const node's [] of a missing key is an invalid node.
  YAML::Node root = core::load_yaml_file(path, "trajectory library");
  if (!root.IsMap()) throw core::InputError(path + ": not a trajectory library (a mapping)");
  TrajectoryLibraryOptions opts;
  std::vector<Trajectory> trajectories;
  std::vector<double> dispersion;
  try {
    const std::set<std::string> known{"format", "options", "dispersion_m2", "trajectories"};
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (!known.count(key))
        throw core::InputError(core::yaml_where(path, it->first) + ": unknown key '" + key + "'");
    }
    if (!root["format"] || root["format"].as<int>() != kFormatVersion) {
      throw core::InputError(path + ": format must be " + std::to_string(kFormatVersion));
    }
    if (root["options"]) {
      core::ConfigSchema schema;
      describe(schema, "options", opts);
      YAML::Node sub;
      sub["options"] = root["options"];
      schema.load_node(sub, path);
    }
    if (root["dispersion_m2"]) dispersion = root["dispersion_m2"].as<std::vector<double>>();
    const YAML::Node list = root["trajectories"];
    if (!list || !list.IsSequence() || list.size() == 0) {
      throw core::InputError(path + ": 'trajectories' must be a non-empty list");
    }
    for (const auto& node : list) {
      if (!node.IsMap() || !node["samples"] || !node["samples"].IsSequence()) {
        throw core::InputError(core::yaml_where(path, node) +
                               ": a trajectory needs a list of samples");
      }
      Trajectory t;
      if (node["candidate"]) t.candidate = node["candidate"].as<int>();
      if (node["turn_rates_rad_s"]) {
        t.turn_rates_rad_s = node["turn_rates_rad_s"].as<std::vector<double>>();
      }
      if (node["climb_rate_m_s"]) t.climb_rate_m_s = node["climb_rate_m_s"].as<double>();
      for (const auto& q : node["samples"]) {
        if (!q.IsSequence() || q.size() != 5) {
          throw core::InputError(core::yaml_where(path, q) +
                                 ": a sample is [x_m, y_m, z_m, yaw_rad, s_m]");
        }
        TrajectorySample sample;
        sample.p = {q[0].as<double>(), q[1].as<double>(), q[2].as<double>()};
        sample.yaw_rad = q[3].as<double>();
        sample.s_m = q[4].as<double>();
        if (!sample.p.allFinite() || !std::isfinite(sample.yaw_rad) || !std::isfinite(sample.s_m) ||
            sample.p.norm() > 1e4) {
          throw core::InputError(core::yaml_where(path, q) +
                                 ": sample values must be finite (within 1e4 m)");
        }
        if (t.samples.empty() ? sample.s_m != 0 : !(sample.s_m > t.samples.back().s_m)) {
          throw core::InputError(core::yaml_where(path, q) +
                                 ": s_m must start at 0 and increase along the samples");
        }
        t.samples.push_back(sample);
      }
      if (t.samples.size() < 2) {
        throw core::InputError(core::yaml_where(path, node) +
                               ": a trajectory needs at least two samples");
      }
      trajectories.push_back(std::move(t));
    }
  } catch (const YAML::Exception& e) {
    throw core::InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return TrajectoryLibrary(std::move(trajectories), std::move(dispersion), opts);
}

}  // namespace thicket::planning
