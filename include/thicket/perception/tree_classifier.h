// Per-pixel tree classifier after Li and Kitani, "Pixel-level hand detection in ego-centric
// videos" (CVPR 2013), sec. 3: every pixel is described by its colour in RGB, HSV and Lab
// averaged over 1, 3 and 5 px windows, plus gradient features, and a random forest gives it a
// probability of being "tree". Dey, Shankar, Zeng et al. use such a classifier as one feature
// group of the monocular depth predictor (sec. "Monocular Depth Prediction").
//
// Here the forest is OpenCV's cv::ml::RTrees grown as regression trees on 0/1 labels: with two
// classes the variance criterion is the Gini criterion, a leaf holds the share of tree pixels
// among its training pixels, and the forest's mean is the probability (as in Breiman's
// probability forests). For speed the image is classified at a reduced size (`scale`) and the
// probability map is upsampled bilinearly to the input size; feature windows are in pixels of
// the reduced image.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <string>
#include <vector>

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::perception {

struct TreeClassifierOptions {
  int trees = 20;                // trees in the forest
  int max_depth = 10;            // depth limit of a tree (root = depth 0)
  int min_node_samples = 10;     // a node with fewer training pixels is not split
  int active_features = 0;       // features tried at each split; 0 = sqrt(feature count)
  int samples_per_image = 1000;  // training pixels drawn per image, half tree, half not
  double scale = 0.25;           // classify on the image resized by this factor (0.25: 80x60)
  int parts = 2;                 // sub-forests grown apart (in parallel); trees split among them
};

// Registers the fields under `prefix` (e.g. "perception.tree").
void describe(core::ConfigSchema& schema, const std::string& prefix, TreeClassifierOptions& opts);

class TreePixelClassifier {
 public:
  // Features per pixel: for each window w in kWindowsPx (box mean over w x w px), the 12
  // channels B, G, R, H, S, V, L, a, b (OpenCV 8-bit conversions), Sobel gradient magnitude,
  // |d/dx|, |d/dy| of the grey image. Column = window index * kChannels + channel.
  static constexpr int kWindowsPx[3] = {1, 3, 5};
  static constexpr int kChannels = 12;
  static constexpr int kFeatureCount = 3 * kChannels;
  // Version 1: one forest under "forest" (written for a single part); 2: "parts" and the
  // sequence "forests".
  static constexpr int kFormatVersion = 2;

  TreePixelClassifier() = default;  // untrained

  // Trains on images (CV_8UC3) and masks (CV_8UC1, same size, non-zero = tree). From each
  // image, resized by opts.scale (a reduced pixel is tree when at least half of its area is),
  // up to samples_per_image / 2 tree pixels and as many non-tree pixels are drawn without
  // replacement (all of a class when it has fewer). Deterministic for a seed: the pixels are
  // drawn with core::Rng(seed); sub-forest i is grown with the cv::theRNG() of the thread
  // growing it (RTrees training draws from it) seeded from `seed` and i (part 0 of a single
  // part: from `seed` alone), restored afterwards. Sub-forests run on cv::getNumThreads()
  // threads, OpenCV sequential inside each.
  // Throws core::InputError for mismatched or empty inputs, invalid options, or when the
  // masks hold no tree pixel or no non-tree pixel.
  static TreePixelClassifier train(const std::vector<cv::Mat>& bgr_images,
                                   const std::vector<cv::Mat>& tree_masks,
                                   const TreeClassifierOptions& opts, std::uint64_t seed);

  bool trained() const { return !roots_.empty(); }
  const TreeClassifierOptions& options() const { return opts_; }

  // Probability of tree per pixel: CV_32F in [0, 1], the size of `bgr` (CV_8UC3).
  // Throws core::InputError when untrained or for an empty or non-8-bit-colour image.
  cv::Mat probability(const cv::Mat& bgr) const;

  // Per-pixel features of `bgr` (CV_8UC3) at its own size: rows = pixels (row-major),
  // kFeatureCount columns, CV_32F. Throws core::InputError for an empty or non-colour image.
  static cv::Mat pixel_features(const cv::Mat& bgr);

  // Writes the classifier as the map `name` into an open FileStorage (e.g. inside a larger
  // model file): format version, options, feature count and the sub-forests ("forests").
  void write(cv::FileStorage& fs, const std::string& name) const;
  // Reads what write() wrote (pass fs[name]). Throws core::InputError when the node is
  // missing or malformed, of another format version or feature layout.
  static TreePixelClassifier read(const cv::FileNode& node);
  // The node `name` of the file at `path`; core::InputError naming the path when the file
  // cannot be opened or parsed (an empty file too) or its node is malformed.
  static TreePixelClassifier read_file(const std::string& path, const std::string& name);
  // write() as the only node of the file at `path`, written durably (core::write_file).
  void write_file(const std::string& path, const std::string& name) const;

 private:
  // The forest's trees in one array, for a prediction loop that gives exactly the values of
  // RTrees::predict (same comparisons, same summation order) about twice as fast.
  struct FlatNode {
    int feature;      // split feature; -1 at a leaf
    float threshold;  // go left when feature value <= threshold
    int child[2];     // left, right indices (greater than this node's); a leaf's are its own
    double value;     // leaf value: share of tree pixels
  };

  // Throws core::InputError when a forest is not a regression forest over kFeatureCount
  // ordered features with well-formed trees.
  TreePixelClassifier(std::vector<cv::Ptr<cv::ml::RTrees>> forests,
                      const TreeClassifierOptions& opts);

  std::vector<cv::Ptr<cv::ml::RTrees>> forests_;
  TreeClassifierOptions opts_;
  std::vector<FlatNode> nodes_;
  std::vector<int> roots_;
};

}  // namespace thicket::perception
