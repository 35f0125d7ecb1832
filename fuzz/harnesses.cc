#include "fuzz/harnesses.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/flow_io.h"
#include "thicket/core/image_io.h"
#include "thicket/core/matrix_io.h"
#include "thicket/experiment/dataset.h"
#include "thicket/experiment/plan.h"
#include "thicket/experiment/settings.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/stereo.h"
#include "thicket/world/point_cloud.h"
#include "thicket/world/stem_map.h"
#include "thicket/world/world_file.h"

namespace thicket::fuzz {
namespace {

namespace fs = std::filesystem;

std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A scratch folder of this process's own (fuzzers run jobs in parallel).
const fs::path& scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("thicket_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// The bytes as the file `name` in the scratch folder; its path.
std::string as_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const fs::path p = scratch() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::runtime_error("fuzz: cannot write " + p.string());
  return p.string();
}

// Runs `load`; the documented rejections are an outcome, anything else escapes.
template <class F>
Outcome guarded(F&& load) {
  try {
    load();
    return Outcome::kAccepted;
  } catch (const core::InputError&) {  // core::ConfigError is one
    return Outcome::kRejected;
  }
}

}  // namespace

Outcome stem_map(const std::uint8_t* data, std::size_t size) {
  const std::string csv = text(data, size);
  world::StemMapOptions strict;
  strict.strict = true;
  guarded([&] { world::parse_stem_map(csv, "fuzz.csv", strict); });     // refuses near stems
  return guarded([&] { world::parse_stem_map(csv, "fuzz.csv", {}); });  // merges them
}

Outcome world_yaml(const std::uint8_t* data, std::size_t size) {
  return guarded([&] {
    const world::WorldSpec spec = world::read_world_file(as_file(data, size, "world.yml"));
    // What loads, the program writes back and reads again.
    const std::string again = (scratch() / "world_again.yml").string();
    world::write_world_file(again, spec);
    world::read_world_file(again);
  });
}

// YAML configuration text; lines "#set key=value" after it are --set assignments.
Outcome config_yaml(const std::uint8_t* data, std::size_t size) {
  return guarded([&] {
    const std::string all = text(data, size);
    // One schema for every input (binding it is the slow part), over settings reset to
    // their defaults before each.
    struct Bound {
      experiment::Settings settings;
      core::ConfigSchema schema;
      Bound() { experiment::describe(schema, settings); }
    };
    static Bound bound;
    bound.settings = experiment::Settings{};
    core::ConfigSchema& schema = bound.schema;
    schema.load_string(all, "fuzz.yml");
    std::size_t at = 0;
    while ((at = all.find("#set ", at)) != std::string::npos) {
      const std::size_t end = all.find('\n', at);
      schema.set(all.substr(at + 5, end == std::string::npos ? std::string::npos : end - at - 5));
      at = end == std::string::npos ? all.size() : end;
    }
    schema.validate();
  });
}

Outcome plan(const std::uint8_t* data, std::size_t size) {
  return guarded([&] {
    const experiment::ExperimentPlan p = experiment::load_plan(as_file(data, size, "plan.yml"));
    experiment::resolve_plan(p, experiment::Settings{}, {});
  });
}

Outcome pfm(const std::uint8_t* data, std::size_t size) {
  return guarded([&] { core::read_pfm(as_file(data, size, "image.pfm")); });
}

Outcome image(const std::uint8_t* data, std::size_t size) {
  return guarded(
      [&] { core::read_image(as_file(data, size, "image.bin"), core::ImageMode::kUnchanged); });
}

Outcome flo(const std::uint8_t* data, std::size_t size) {
  return guarded([&] { core::read_flo(as_file(data, size, "flow.flo")); });
}

Outcome ply(const std::uint8_t* data, std::size_t size) {
  return guarded([&] { world::parse_ply_points(text(data, size), "fuzz.ply"); });
}

Outcome calib(const std::uint8_t* data, std::size_t size) {
  return guarded([&] { perception::read_middlebury_calib(as_file(data, size, "calib.txt")); });
}

Outcome depth_model(const std::uint8_t* data, std::size_t size) {
  return guarded([&] { perception::DepthModel::load(as_file(data, size, "depth.yml")); });
}

Outcome manifest(const std::uint8_t* data, std::size_t size) {
  return guarded([&] {
    const fs::path dir = scratch() / "dataset";
    fs::create_directories(dir);
    as_file(data, size, "dataset/manifest.json");
    experiment::read_manifest(dir);
  });
}

Outcome matrix(const std::uint8_t* data, std::size_t size) {
  return guarded([&] { core::read_float_matrix(as_file(data, size, "matrix.bin")); });
}

const std::vector<NamedHarness>& harnesses() {
  static const std::vector<NamedHarness> all = {{"stem_map", stem_map},
                                                {"world_yaml", world_yaml},
                                                {"config_yaml", config_yaml},
                                                {"plan", plan},
                                                {"pfm", pfm},
                                                {"flo", flo},
                                                {"ply", ply},
                                                {"calib", calib},
                                                {"depth_model", depth_model},
                                                {"manifest", manifest},
                                                {"matrix", matrix},
                                                {"image", image}};
  return all;
}

}  // namespace thicket::fuzz
