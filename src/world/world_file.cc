#include "thicket/world/world_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/yaml_file.h"

namespace thicket::world {
namespace {

constexpr int kFormatVersion = 1;
constexpr double kMaxCoordinateM = 1e7, kMaxDbhM = 10, kMaxHeightM = 200;

}  // namespace

Forest build_forest(const WorldSpec& spec) {
  Ground ground(spec.ground, spec.seed);
  std::vector<Tree> trees;
  trees.reserve(spec.stems.size());
  for (const Stem& s : spec.stems) {
    trees.push_back(
        grow_tree(s, ground.height(s.xy_m.x(), s.xy_m.y()), spec.tree_shape, spec.seed));
  }
  return Forest(std::move(trees), ground);
}

Rect stems_extent(const std::vector<Stem>& stems) {
  if (stems.empty()) return {};
  Rect r{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Stem& s : stems) {
    r.min_x = std::min(r.min_x, s.xy_m.x()), r.min_y = std::min(r.min_y, s.xy_m.y());
    r.max_x = std::max(r.max_x, s.xy_m.x()), r.max_y = std::max(r.max_y, s.xy_m.y());
  }
  return r;
}

void write_world_file(const std::string& path, const WorldSpec& spec) {
  std::ofstream out(path);
  if (!out) throw core::InputError(path + ": cannot write the world file");
  WorldSpec copy = spec;  // the schema binds mutable references
  core::ConfigSchema schema;
  describe(schema, "ground", copy.ground);
  describe(schema, "tree_shape", copy.tree_shape);
  out << "# thicket world file: the stems of one forest; branches and foliage grow again from\n"
         "# (seed, id). Stems are [id, x_m, y_m, dbh_m, height_m].\n";
  out << "format: " << kFormatVersion << "\n";
  out << "seed: " << spec.seed << "\n";
  out << "source: " << core::yaml_quoted(spec.source) << "\n";
  out << std::setprecision(10);
  out << "extent_m: [" << spec.extent.min_x << ", " << spec.extent.min_y << ", "
      << spec.extent.max_x << ", " << spec.extent.max_y << "]\n";
  out << schema.dump_yaml();
  out << "stems:\n";
  for (const Stem& s : spec.stems) {
    out << "  - [" << s.id << ", " << s.xy_m.x() << ", " << s.xy_m.y() << ", " << s.dbh_m << ", "
        << s.height_m << "]\n";
  }
  if (!out) throw core::InputError(path + ": write failed");
}

WorldSpec read_world_file(const std::string& path) {
  // Not const: a const node's [] of a missing key is an invalid node.
  YAML::Node root = core::load_yaml_file(path, "world file");
  if (!root.IsMap()) throw core::InputError(path + ": not a world file (expected a mapping)");
  WorldSpec spec;
  core::ConfigSchema schema;
  describe(schema, "ground", spec.ground);
  describe(schema, "tree_shape", spec.tree_shape);
  const std::set<std::string> known{"format", "seed",       "source", "extent_m",
                                    "ground", "tree_shape", "stems"};
  try {
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (!known.count(key))
        throw core::InputError(core::yaml_where(path, it->first) + ": unknown key '" + key + "'");
    }
    if (!root["format"] || root["format"].as<int>() != kFormatVersion) {
      throw core::InputError(path + ": format must be " + std::to_string(kFormatVersion));
    }
    if (root["seed"]) spec.seed = root["seed"].as<std::uint64_t>();
    if (root["source"]) spec.source = root["source"].as<std::string>();
    YAML::Node sub;
    sub["ground"] = root["ground"];
    sub["tree_shape"] = root["tree_shape"];
    if (root["ground"] || root["tree_shape"]) schema.load_node(sub, path);
    schema.validate();
    const YAML::Node stems = root["stems"];
    if (!stems || !stems.IsSequence()) throw core::InputError(path + ": 'stems' must be a list");
    std::set<std::uint64_t> ids;
    for (const auto& s : stems) {
      if (!s.IsSequence() || s.size() != 5) {
        throw core::InputError(core::yaml_where(path, s) +
                               ": a stem is [id, x_m, y_m, dbh_m, height_m]");
      }
      Stem stem;
      stem.id = s[0].as<std::uint64_t>();
      stem.xy_m = Vec2(s[1].as<double>(), s[2].as<double>());
      stem.dbh_m = s[3].as<double>();
      stem.height_m = s[4].as<double>();
      if (!(std::abs(stem.xy_m.x()) <= kMaxCoordinateM &&
            std::abs(stem.xy_m.y()) <= kMaxCoordinateM)) {
        throw core::InputError(core::yaml_where(path, s) +
                               ": x_m and y_m must be finite and within 1e7 m");
      }
      if (!(stem.dbh_m > 0 && stem.dbh_m <= kMaxDbhM)) {
        throw core::InputError(core::yaml_where(path, s) +
                               ": dbh_m must be positive and at most 10 m");
      }
      if (!(stem.height_m >= 0 && stem.height_m <= kMaxHeightM)) {
        throw core::InputError(core::yaml_where(path, s) + ": height_m must be in [0, 200] m");
      }
      if (!ids.insert(stem.id).second) {
        throw core::InputError(core::yaml_where(path, s) + ": stem id " + std::to_string(stem.id) +
                               " repeats");
      }
      spec.stems.push_back(stem);
    }
    if (root["extent_m"]) {
      auto e = root["extent_m"].as<std::vector<double>>();
      if (e.size() != 4)
        throw core::InputError(core::yaml_where(path, root["extent_m"]) +
                               ": extent_m has 4 values");
      spec.extent = {e[0], e[1], e[2], e[3]};
    } else {
      spec.extent = stems_extent(spec.stems);
    }
  } catch (const YAML::Exception& e) {
    throw core::InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return spec;
}

}  // namespace thicket::world
