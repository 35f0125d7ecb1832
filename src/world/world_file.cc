#include "thicket/world/world_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/core/yaml_file.h"
#include "thicket/world/limits.h"
#include "thicket/world/undergrowth.h"

namespace thicket::world {
namespace {

constexpr int kFormatVersion = 1;

}  // namespace

Forest build_forest(const WorldSpec& spec) {
  Ground ground(spec.ground, spec.seed);
  std::vector<Tree> trees;
  trees.reserve(spec.stems.size());
  for (const Stem& s : spec.stems) {
    trees.push_back(
        grow_tree(s, ground.height(s.xy_m.x(), s.xy_m.y()), spec.tree_shape, spec.seed));
  }
  // After the stems' trees: trees()[i] stays the tree of stems[i].
  for (Tree& t : grow_undergrowth(spec.extent, spec.stems, ground, spec.tree_shape, spec.seed)) {
    trees.push_back(std::move(t));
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

Vec2 near_origin_shift(const Rect& extent) {
  auto shift = [](double lo, double hi) {
    if (std::max(std::abs(lo), std::abs(hi)) <= kNearOriginM) return 0.0;
    return -1000.0 * std::floor(lo / 1000.0);
  };
  return {shift(extent.min_x, extent.max_x), shift(extent.min_y, extent.max_y)};
}

Vec2 shift_near_origin(WorldSpec& spec) {
  const Vec2 d = near_origin_shift(spec.extent);
  if (d.isZero()) return d;
  for (Stem& s : spec.stems) s.xy_m += d;
  spec.extent = {spec.extent.min_x + d.x(), spec.extent.min_y + d.y(), spec.extent.max_x + d.x(),
                 spec.extent.max_y + d.y()};
  return d;
}

void write_world_file(const std::string& path, const WorldSpec& spec) {
  // Refuse to write what read_world_file would refuse.
  if (const std::string e = extent_range_error(spec.extent); !e.empty()) {
    throw core::InputError(path + ": cannot write the world: " + e);
  }
  for (const Stem& s : spec.stems) {
    if (const std::string e = stem_range_error(s); !e.empty()) {
      throw core::InputError(path + ": cannot write the world: stem " + std::to_string(s.id) + " " +
                             e);
    }
  }
  std::ostringstream out;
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
  core::write_file(path, out.str());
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
      const std::string key = core::yaml_as<std::string>(it->first, path, "key", "a string");
      if (!known.count(key))
        throw core::InputError(core::yaml_where(path, it->first) + ": unknown key '" + key + "'");
    }
    if (!root["format"] ||
        core::yaml_as<int>(root["format"], path, "format", "an integer") != kFormatVersion) {
      throw core::InputError(path + ": format must be " + std::to_string(kFormatVersion));
    }
    if (root["seed"])
      spec.seed =
          core::yaml_as<std::uint64_t>(root["seed"], path, "seed", "an integer in [0, 2^64)");
    if (root["source"])
      spec.source = core::yaml_as<std::string>(root["source"], path, "source", "a string");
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
      const auto num = [&](int i, const char* key) {
        return core::yaml_as<double>(s[i], path, std::string("stems: ") + key, "a number");
      };
      stem.id = core::yaml_as<std::uint64_t>(s[0], path, "stems: id", "an integer in [0, 2^64)");
      stem.xy_m = Vec2(num(1, "x_m"), num(2, "y_m"));
      stem.dbh_m = num(3, "dbh_m");
      stem.height_m = num(4, "height_m");
      if (const std::string e = stem_range_error(stem); !e.empty()) {
        throw core::InputError(core::yaml_where(path, s) + ": stem " + e);
      }
      if (!ids.insert(stem.id).second) {
        throw core::InputError(core::yaml_where(path, s) + ": stem id " + std::to_string(stem.id) +
                               " repeats");
      }
      spec.stems.push_back(stem);
    }
    if (root["extent_m"]) {
      auto e = core::yaml_as<std::vector<double>>(root["extent_m"], path, "extent_m",
                                                  "a list of 4 numbers");
      if (e.size() != 4)
        throw core::InputError(core::yaml_where(path, root["extent_m"]) +
                               ": extent_m has 4 values");
      spec.extent = {e[0], e[1], e[2], e[3]};
      if (const std::string err = extent_range_error(spec.extent); !err.empty()) {
        throw core::InputError(core::yaml_where(path, root["extent_m"]) + ": " + err);
      }
    } else {
      spec.extent = stems_extent(spec.stems);
    }
  } catch (const YAML::Exception& e) {
    throw core::InputError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return spec;
}

}  // namespace thicket::world
