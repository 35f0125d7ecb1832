#include <charconv>
#include <iostream>
#include <optional>
#include <sstream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/experiment/world_loading.h"
#include "thicket/render/overhead.h"

namespace thicket::app {
namespace fs = std::filesystem;

void say(const Common& c, const std::string& line) {
  if (!c.quiet) std::cerr << line << "\n";
}

std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) {
    throw core::InputError("--seed " + text +
                           ": expected a whole number in [0, 18446744073709551615]");
  }
  return v;
}

constexpr double kMaxAreaM2 = 4e7;

std::pair<double, double> parse_extent(const std::string& text) {
  const auto x = text.find('x');
  try {
    if (x != std::string::npos) {
      std::size_t a = 0, b = 0;
      const double w = std::stod(text.substr(0, x), &a);
      const double h = std::stod(text.substr(x + 1), &b);
      if (a == x && b == text.size() - x - 1 && w > 0 && h > 0) {
        if (w * h > kMaxAreaM2) {
          throw core::InputError("--extent " + text + ": at most 40 km^2 (" +
                                 std::to_string(kMaxAreaM2) + " m^2)");
        }
        return {w, h};
      }
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
  }
  throw core::InputError("--extent " + text +
                         ": expected WxH in metres, both positive (e.g. 200x100)");
}

namespace {

void write_world(const Common& c, const world::WorldSpec& spec, const std::string& default_name) {
  const fs::path out = c.out.empty() ? fs::path(default_name) : fs::path(c.out);
  core::StagedOutput staged(out.has_parent_path() ? out.parent_path() : fs::path("."));
  world::write_world_file(staged.stage(out.filename().string()).string(), spec);
  staged.commit();
  say(c, "wrote " + out.string() + " (" + std::to_string(spec.stems.size()) + " trees)");
}

}  // namespace

void cmd_world_generate(const Settings& s, const Common& c, const std::string& extent) {
  const auto& opts = s.generator;
  const auto [w, h] = parse_extent(extent);
  world::WorldSpec spec;
  spec.seed = c.seed;
  std::ostringstream src;
  src << "generator, density " << opts.density_per_m2 << " per m^2, seed " << c.seed;
  spec.source = src.str();
  spec.extent = {0, -0.5 * h, w, 0.5 * h};
  spec.ground = s.ground;
  spec.tree_shape = s.tree;
  spec.stems = world::ForestGenerator(opts, c.seed).stems_in(spec.extent);
  experiment::fill_heights(spec, world::build_forest(spec));
  write_world(c, spec, "world.yml");
}

void cmd_world_import(const Settings& s, const Common& c, const std::string& stem_map) {
  const fs::path out = c.out.empty() ? fs::path("world.yml") : fs::path(c.out);
  std::error_code ec;
  if (fs::equivalent(out, stem_map, ec)) {
    throw core::InputError("--out " + out.string() +
                           ": is the stem map being imported; choose "
                           "another --out");
  }
  auto spec = experiment::load_world("", stem_map, s, c.seed);
  experiment::fill_heights(spec, experiment::build_forest_of(spec, stem_map));
  write_world(c, spec, "world.yml");
}

void cmd_world_show(const Settings& s, const Common& c, const WorldArgs& w, double px_per_m) {
  const auto spec = experiment::load_world(w.world_path, w.stem_map_path, s, c.seed);
  const world::Forest forest =
      experiment::build_forest_of(spec, w.world_path.empty() ? w.stem_map_path : w.world_path);
  render::OverheadOptions o;
  o.px_per_m = px_per_m;
  std::optional<render::OverheadMap> built;
  try {
    built.emplace(forest, spec.extent, o);
  } catch (const core::InputError& e) {
    throw core::InputError(std::string("--px-per-m: ") + e.what());
  }
  render::OverheadMap& map = *built;
  const fs::path out = c.out.empty() ? fs::path("overhead.png") : fs::path(c.out);
  core::StagedOutput staged(out.has_parent_path() ? out.parent_path() : fs::path("."));
  core::write_image(staged.stage(out.filename().string()).string(), map.image(),
                    out.extension().empty() ? ".png" : out.extension().string());
  staged.commit();
  say(c, "wrote " + out.string());
}

}  // namespace thicket::app
