// Training data sets of the depth predictor: frame pairs rendered along training flights
// through many generated forests, per-patch depth labels and the cached feature groups.
// Folder layout (docs/cli.md):
//   manifest.json              what the set holds (format version, sizes, groups, frames)
//   images/NNNNNN_prev.png     previous frame, NNNNNN.png current frame,
//   images/NNNNNN_classes.png  class mask of the current frame (render::PixelClass values)
//   labels.bin                 per-patch labels (frames x patches; NaN: unlabelled)
//   labels_groundtruth.bin     per-patch labels from the simulator's depth (for evaluation)
//   features/<group>.bin       cached features (frames * patches rows x group dims)
//   tree_classifier.yml        the pixel classifier the tree features were computed with
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "thicket/core/config.h"
#include "thicket/perception/feature_group.h"
#include "thicket/perception/feature_set.h"

namespace thicket::experiment {

struct DatasetOptions {
  int frames_per_world = 40;                                     // pairs rendered in one forest
  double world_length_m = 80.0;                                  // forest extent along x
  double world_width_m = 30.0;                                   // forest extent along y
  std::vector<double> densities_per_m2{1.0 / 36, 1.0 / 144};     // cycled over the forests
  std::string illuminations = "summer,winter,overcast,low-sun";  // cycled over the forests
  int tree_training_frames = 150;  // frames whose class masks train the tree classifier
  int tree_training_seed = 5;      // seed of the tree classifier's pixel sampling
};

void describe(core::ConfigSchema& schema, const std::string& prefix, DatasetOptions& opts);

// The non-empty items of a comma list ("summer,winter").
std::vector<std::string> split_list(const std::string& text);

struct DatasetFrame {
  int world = 0;
  double density_per_m2 = 0;
  std::string illumination;
  double speed_m_s = 0;  // manifest key speed_mps (format 1)
};

struct DatasetManifest {
  static constexpr int kFormatVersion = 1;
  int frames = 0;
  int worlds = 0;
  int width_px = 0, height_px = 0, patch_px = 0;
  std::string labels = "groundtruth";  // groundtruth or stereo
  double max_depth_m = 30.0;
  std::uint64_t seed = 0;
  std::vector<perception::GroupSlice> groups;  // cached groups (offset 0 each: one file each)
  std::string tree_fingerprint;                // of tree_classifier.yml
  std::string camera_profile = "clean";        // render.camera.profile of its images
  std::vector<DatasetFrame> frame_info;
  int patches() const { return (width_px / patch_px) * (height_px / patch_px); }
};

void write_manifest(const std::filesystem::path& path, const DatasetManifest& m);
// Reads dir/manifest.json; throws core::InputError naming the file and key.
DatasetManifest read_manifest(const std::filesystem::path& dir);

// Paths inside a data set.
std::filesystem::path image_path(const std::filesystem::path& dir, int frame,
                                 const std::string& suffix);  // "", "_prev", "_classes"
std::filesystem::path feature_path(const std::filesystem::path& dir, const std::string& group);

// Cached features of `groups`, side by side (frames * patches rows); a group the set does not
// hold is a core::InputError.
cv::Mat load_features(const std::filesystem::path& dir, const DatasetManifest& m,
                      const std::vector<std::string>& groups);
// labels.bin or labels_groundtruth.bin as one column (frames * patches rows).
cv::Mat load_labels(const std::filesystem::path& dir, const DatasetManifest& m,
                    const std::string& file);

// A fingerprint (hex hash) of a tree classifier's serialised form.
std::string tree_fingerprint(const perception::TreePixelClassifier& classifier);

}  // namespace thicket::experiment
