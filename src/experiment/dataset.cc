#include "thicket/experiment/dataset.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/matrix_io.h"
#include "thicket/core/output.h"
#include "thicket/core/random.h"
#include "thicket/render/illumination.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

void describe(core::ConfigSchema& s, const std::string& p, DatasetOptions& o) {
  s.add(p + ".frames_per_world", &o.frames_per_world, "", "frame pairs rendered in one forest")
      .min(1);
  s.add(p + ".world_length_m", &o.world_length_m, "m", "forest extent along x").min(10);
  s.add(p + ".world_width_m", &o.world_width_m, "m", "forest extent along y").min(10);
  s.add(p + ".densities_per_m2", &o.densities_per_m2, "1/m^2",
        "tree densities cycled over the forests");
  s.check(p + ".densities_per_m2", "non-empty, each in (0, 1]", [&o] {
    if (o.densities_per_m2.empty()) return false;
    for (double d : o.densities_per_m2) {
      if (!(d > 0 && d <= 1)) return false;
    }
    return true;
  });
  s.add(p + ".illuminations", &o.illuminations, "",
        "comma list of illumination presets cycled over the forests");
  s.check(p + ".illuminations", "a non-empty comma list of summer|winter|overcast|low-sun", [&o] {
    const auto items = split_list(o.illuminations);
    const auto& known = render::illumination_names();
    return !items.empty() && std::all_of(items.begin(), items.end(), [&](const std::string& i) {
      return std::find(known.begin(), known.end(), i) != known.end();
    });
  });
  s.add(p + ".tree_training_frames", &o.tree_training_frames, "",
        "frames whose class masks train the tree classifier")
      .min(1);
  s.add(p + ".tree_training_seed", &o.tree_training_seed, "",
        "seed of the tree classifier's pixel sampling");
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void write_manifest(const fs::path& path, const DatasetManifest& m) {
  json j;
  j["format_version"] = DatasetManifest::kFormatVersion;
  j["kind"] = "thicket-dataset";
  j["frames"] = m.frames;
  j["worlds"] = m.worlds;
  j["width_px"] = m.width_px;
  j["height_px"] = m.height_px;
  j["patch_px"] = m.patch_px;
  j["labels"] = m.labels;
  j["max_depth_m"] = m.max_depth_m;
  j["seed"] = m.seed;
  j["tree_fingerprint"] = m.tree_fingerprint;
  j["camera_profile"] = m.camera_profile;
  for (const auto& g : m.groups) j["groups"].push_back({{"name", g.name}, {"dims", g.dims}});
  for (const auto& f : m.frame_info) {
    j["frame_info"].push_back({{"world", f.world},
                               {"density_per_m2", f.density_per_m2},
                               {"illumination", f.illumination},
                               {"speed_mps", f.speed_m_s}});
  }
  core::write_file(path, j.dump(1) + "\n");
}

namespace {

// A whole number of a manifest in [lo, hi]: a float, or one beyond int, is refused rather
// than converted (an out-of-range conversion is undefined; found by fuzz_manifest).
double whole(const json& j, const char* key, double lo = -2147483648.0, double hi = 2147483647.0) {
  const json& v = j.at(key);
  if (!v.is_number_integer())
    throw core::InputError(std::string(key) + ": expected a whole number");
  const double x = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>())
                                          : static_cast<double>(v.get<std::int64_t>());
  if (x < lo || x > hi) {
    throw core::InputError(std::string(key) + ": " + v.dump() + " is out of range");
  }
  return x;
}

}  // namespace

DatasetManifest read_manifest(const fs::path& dir) {
  const fs::path path = dir / "manifest.json";
  std::ifstream in(path);
  if (!in)
    throw core::InputError(path.string() + ": cannot open (is " + dir.string() +
                           " a data set from `thicket dataset generate`?)");
  DatasetManifest m;
  try {
    const json j = json::parse(in);
    if (j.at("kind").get<std::string>() != "thicket-dataset") {
      throw core::InputError(path.string() + ": not a thicket data set (kind)");
    }
    const int version = static_cast<int>(whole(j, "format_version"));
    if (version != DatasetManifest::kFormatVersion) {
      throw core::InputError(path.string() + ": format version " + std::to_string(version) +
                             ", this thicket reads " +
                             std::to_string(DatasetManifest::kFormatVersion));
    }
    m.frames = static_cast<int>(whole(j, "frames"));
    m.worlds = static_cast<int>(whole(j, "worlds"));
    m.width_px = static_cast<int>(whole(j, "width_px"));
    m.height_px = static_cast<int>(whole(j, "height_px"));
    m.patch_px = static_cast<int>(whole(j, "patch_px"));
    m.labels = j.at("labels").get<std::string>();
    m.max_depth_m = j.at("max_depth_m").get<double>();
    whole(j, "seed", 0, 1.8446744073709552e19);  // a whole number, not negative: exact below
    m.seed = j.at("seed").get<std::uint64_t>();
    m.tree_fingerprint = j.at("tree_fingerprint").get<std::string>();
    // Sets written before camera profiles were made with the ideal images.
    m.camera_profile = j.value("camera_profile", std::string("clean"));
    for (const auto& g : j.at("groups")) {
      m.groups.push_back({g.at("name").get<std::string>(), 0, static_cast<int>(whole(g, "dims"))});
    }
    for (const auto& f : j.at("frame_info")) {
      m.frame_info.push_back(
          {static_cast<int>(whole(f, "world")), f.at("density_per_m2").get<double>(),
           f.at("illumination").get<std::string>(), f.at("speed_mps").get<double>()});
    }
  } catch (const json::exception& e) {
    throw core::InputError(path.string() + ": " + e.what());
  }
  if (m.patch_px <= 0 || m.width_px % m.patch_px || m.height_px % m.patch_px ||
      static_cast<int>(m.frame_info.size()) != m.frames) {
    throw core::InputError(path.string() + ": inconsistent sizes (patch_px, frames)");
  }
  return m;
}

fs::path image_path(const fs::path& dir, int frame, const std::string& suffix) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d", frame);
  return dir / "images" / (std::string(name) + suffix + ".png");
}

fs::path feature_path(const fs::path& dir, const std::string& group) {
  return dir / "features" / (group + ".bin");
}

cv::Mat load_features(const fs::path& dir, const DatasetManifest& m,
                      const std::vector<std::string>& groups) {
  const int rows = m.frames * m.patches();
  std::vector<cv::Mat> blocks;
  for (const auto& name : groups) {
    const perception::GroupSlice* slice = nullptr;
    for (const auto& g : m.groups) {
      if (g.name == name) slice = &g;
    }
    if (!slice)
      throw core::InputError(dir.string() + ": the data set holds no '" + name + "' features");
    cv::Mat block = core::read_float_matrix(feature_path(dir, name).string());
    if (block.rows != rows || block.cols != slice->dims) {
      throw core::InputError(feature_path(dir, name).string() + ": " + std::to_string(block.rows) +
                             "x" + std::to_string(block.cols) + ", the manifest says " +
                             std::to_string(rows) + "x" + std::to_string(slice->dims));
    }
    blocks.push_back(block);
  }
  cv::Mat out;
  cv::hconcat(blocks, out);
  return out;
}

cv::Mat load_labels(const fs::path& dir, const DatasetManifest& m, const std::string& file) {
  cv::Mat labels = core::read_float_matrix((dir / file).string());
  if (labels.rows != m.frames || labels.cols != m.patches()) {
    throw core::InputError((dir / file).string() + ": " + std::to_string(labels.rows) + "x" +
                           std::to_string(labels.cols) + ", expected frames x patches " +
                           std::to_string(m.frames) + "x" + std::to_string(m.patches()));
  }
  return labels.reshape(1, m.frames * m.patches());
}

std::string tree_fingerprint(const perception::TreePixelClassifier& classifier) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  classifier.write(fs, "tree_classifier");
  const std::string text = fs.releaseAndGetString();
  std::uint64_t h = 0x84222325cbf29ce4ULL;
  for (unsigned char c : text) h = core::mix64(h ^ c);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace thicket::experiment
