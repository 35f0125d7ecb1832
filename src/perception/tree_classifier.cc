#include "thicket/perception/tree_classifier.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "file_storage_internal.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/parallel.h"
#include "thicket/core/random.h"

namespace thicket::perception {
namespace {

void check_colour_image(const cv::Mat& bgr, const std::string& what) {
  if (bgr.empty()) throw core::InputError("tree classifier: " + what + " is empty");
  if (bgr.type() != CV_8UC3) {
    throw core::InputError("tree classifier: " + what + " must be 8-bit colour (BGR)");
  }
}

void check_options(const TreeClassifierOptions& o) {
  core::validate(o, "perception.tree_classifier");
}

// Moves `k` of the indices, drawn uniformly without replacement, to the front.
void draw_front(std::vector<int>& idx, std::size_t k, core::Rng& rng) {
  k = std::min(k, idx.size());
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t pick = j + static_cast<std::size_t>(rng() % (idx.size() - j));
    std::swap(idx[j], idx[pick]);
  }
}

int read_int(const cv::FileNode& node, const std::string& key) {
  const cv::FileNode n = node[key];
  if (n.empty() || !n.isInt()) {
    throw core::InputError("tree classifier: model node '" + node.name() + "' has no integer '" +
                           key + "'");
  }
  return static_cast<int>(n);
}

double read_real(const cv::FileNode& node, const std::string& key) {
  const cv::FileNode n = node[key];
  if (n.empty() || !(n.isReal() || n.isInt())) {
    throw core::InputError("tree classifier: model node '" + node.name() + "' has no number '" +
                           key + "'");
  }
  return static_cast<double>(n);
}

// The size at which an image of size `full` is classified.
cv::Size reduced_size(cv::Size full, double scale) {
  if (scale >= 1.0) return full;
  return {std::max(1, static_cast<int>(std::lround(full.width * scale))),
          std::max(1, static_cast<int>(std::lround(full.height * scale)))};
}

// An untrained regression forest of `trees` trees with the options' growth limits.
cv::Ptr<cv::ml::RTrees> grow_forest(const TreeClassifierOptions& opts, int trees) {
  cv::Ptr<cv::ml::RTrees> forest = cv::ml::RTrees::create();
  forest->setMaxDepth(opts.max_depth);
  forest->setMinSampleCount(opts.min_node_samples);
  forest->setUseSurrogates(false);
  forest->setCVFolds(0);
  forest->setCalculateVarImportance(false);
  forest->setActiveVarCount(opts.active_features);
  forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, trees, 0.0));
  return forest;
}

}  // namespace

void describe(core::ConfigSchema& s, const std::string& p, TreeClassifierOptions& o) {
  s.add(p + ".trees", &o.trees, "", "trees in the random forest").min(1).max(500);
  s.add(p + ".max_depth", &o.max_depth, "", "depth limit of a tree (root = 0)").min(1).max(30);
  s.add(p + ".min_node_samples", &o.min_node_samples, "px",
        "a node with fewer training pixels is not split")
      .min(1);
  s.add(p + ".active_features", &o.active_features, "",
        "features tried at each split; 0 = sqrt(feature count)")
      .min(0)
      .max(TreePixelClassifier::kFeatureCount);
  s.add(p + ".samples_per_image", &o.samples_per_image, "px",
        "training pixels drawn per image, half tree and half not")
      .min(2);
  s.add(p + ".scale", &o.scale, "", "classify on the image resized by this factor")
      .min(0.0, true)
      .max(1.0);
  s.add(p + ".parts", &o.parts, "",
        "the forest is grown as this many sub-forests, the trees shared among them, in "
        "parallel when threads are free (the same trees for any thread count)")
      .min(1)
      .max(64);
}

TreePixelClassifier::TreePixelClassifier(std::vector<cv::Ptr<cv::ml::RTrees>> forests,
                                         const TreeClassifierOptions& opts)
    : forests_(std::move(forests)), opts_(opts) {
  auto fail = [](const std::string& what) {
    throw core::InputError("tree classifier: the forest " + what);
  };
  if (forests_.empty()) fail("is empty");
  for (const auto& forest : forests_) {
    if (forest.empty() || !forest->isTrained()) fail("is empty");
    if (forest->isClassifier()) fail("is a classification forest, expected regression");
    if (forest->getVarCount() != kFeatureCount) {
      fail("has " + std::to_string(forest->getVarCount()) + " features, expected " +
           std::to_string(kFeatureCount));
    }
    // One array for all sub-forests: this forest's indices are shifted by `base`.
    const std::vector<cv::ml::DTrees::Node>& nodes = forest->getNodes();
    const std::vector<cv::ml::DTrees::Split>& splits = forest->getSplits();
    const int count = static_cast<int>(nodes.size());
    const int base = static_cast<int>(nodes_.size());
    nodes_.resize(nodes_.size() + nodes.size());
    for (int i = 0; i < count; ++i) {
      const cv::ml::DTrees::Node& n = nodes[i];
      FlatNode& f = nodes_[base + i];
      f.value = n.value;
      f.feature = -1;
      f.threshold = 0.0f;
      f.child[0] = f.child[1] = base + i;
      if (n.split < 0) continue;
      if (n.split >= static_cast<int>(splits.size())) fail("has a node with a missing split");
      const cv::ml::DTrees::Split& s = splits[n.split];
      if (s.varIdx < 0 || s.varIdx >= kFeatureCount || s.inversed) {
        fail("has a split that is not 'feature <= threshold' on one of the features");
      }
      // Children come after their parent in OpenCV's node order (training and reading alike);
      // requiring it here also guarantees that every descent ends.
      if (n.left <= i || n.right <= i || n.left >= count || n.right >= count) {
        fail("has a node whose children are out of order");
      }
      f.feature = s.varIdx;
      f.threshold = s.c;
      f.child[0] = base + n.left;
      f.child[1] = base + n.right;
    }
    const std::vector<int>& roots = forest->getRoots();
    if (roots.empty()) fail("has no trees");
    for (const int r : roots) {
      if (r < 0 || r >= count) fail("has a root out of range");
      roots_.push_back(base + r);
    }
  }
}

cv::Mat TreePixelClassifier::pixel_features(const cv::Mat& bgr) {
  check_colour_image(bgr, "image");
  cv::Mat hsv, lab, gray;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::Mat gx, gy, mag;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3);
  cv::magnitude(gx, gy, mag);
  gx = cv::abs(gx);
  gy = cv::abs(gy);
  cv::Mat bgr_f, hsv_f, lab_f;
  bgr.convertTo(bgr_f, CV_32F);
  hsv.convertTo(hsv_f, CV_32F);
  lab.convertTo(lab_f, CV_32F);
  cv::Mat channels;  // kChannels channels, CV_32F
  cv::merge(std::vector<cv::Mat>{bgr_f, hsv_f, lab_f, mag, gx, gy}, channels);
  CV_Assert(channels.channels() == kChannels);

  const int n = bgr.rows * bgr.cols;
  std::vector<cv::Mat> blocks;
  for (const int w : kWindowsPx) {
    cv::Mat averaged;
    if (w == 1) {
      averaged = channels;
    } else {
      cv::blur(channels, averaged, cv::Size(w, w), cv::Point(-1, -1), cv::BORDER_REFLECT_101);
    }
    blocks.push_back(averaged.reshape(1, n));
  }
  cv::Mat out;
  cv::hconcat(blocks, out);
  return out;
}

TreePixelClassifier TreePixelClassifier::train(const std::vector<cv::Mat>& bgr_images,
                                               const std::vector<cv::Mat>& tree_masks,
                                               const TreeClassifierOptions& opts,
                                               std::uint64_t seed) {
  check_options(opts);
  if (bgr_images.empty()) throw core::InputError("tree classifier: no training images");
  if (bgr_images.size() != tree_masks.size()) {
    throw core::InputError("tree classifier: " + std::to_string(bgr_images.size()) +
                           " images but " + std::to_string(tree_masks.size()) + " masks");
  }
  core::Rng rng(seed);
  const std::size_t per_class = static_cast<std::size_t>(opts.samples_per_image / 2);
  cv::Mat samples(0, kFeatureCount, CV_32F);
  std::vector<float> labels;
  std::size_t tree_count = 0;
  for (std::size_t i = 0; i < bgr_images.size(); ++i) {
    const std::string which = "training image " + std::to_string(i);
    check_colour_image(bgr_images[i], which);
    const cv::Mat& mask = tree_masks[i];
    if (mask.type() != CV_8UC1 || mask.size() != bgr_images[i].size()) {
      throw core::InputError("tree classifier: mask " + std::to_string(i) +
                             " must be 8-bit grey and the size of its image");
    }
    const cv::Size small = reduced_size(bgr_images[i].size(), opts.scale);
    cv::Mat image = bgr_images[i], tree = mask != 0;  // 255 = tree
    if (small != image.size()) {
      cv::resize(bgr_images[i], image, small, 0, 0, cv::INTER_AREA);
      cv::resize(cv::Mat(mask != 0), tree, small, 0, 0, cv::INTER_AREA);
    }
    const cv::Mat features = pixel_features(image);
    std::vector<int> tree_idx, other_idx;
    for (int y = 0; y < tree.rows; ++y) {
      const std::uint8_t* row = tree.ptr<std::uint8_t>(y);
      for (int x = 0; x < tree.cols; ++x) {
        (row[x] >= 128 ? tree_idx : other_idx).push_back(y * tree.cols + x);
      }
    }
    draw_front(tree_idx, per_class, rng);
    draw_front(other_idx, per_class, rng);
    const std::size_t nt = std::min(per_class, tree_idx.size());
    const std::size_t no = std::min(per_class, other_idx.size());
    for (std::size_t j = 0; j < nt; ++j) samples.push_back(features.row(tree_idx[j]));
    for (std::size_t j = 0; j < no; ++j) samples.push_back(features.row(other_idx[j]));
    labels.insert(labels.end(), nt, 1.0f);
    labels.insert(labels.end(), no, 0.0f);
    tree_count += nt;
  }
  if (tree_count == 0 || tree_count == labels.size()) {
    throw core::InputError(std::string("tree classifier: the training masks hold no ") +
                           (tree_count == 0 ? "tree pixel (non-zero)" : "non-tree pixel (zero)") +
                           " at the classification scale");
  }

  // All features and the response are ordered: regression on the 0/1 label.
  const cv::Mat var_type(1, kFeatureCount + 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  const cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32F, labels.data());
  const int parts = std::min(opts.parts, opts.trees);
  std::vector<cv::Ptr<cv::ml::RTrees>> forests(static_cast<std::size_t>(parts));
  const int workers = cv::getNumThreads();
  const core::OpenCvThreads sequential(0);
  core::parallel_for(forests.size(), workers, [&](std::size_t i) {
    const int part = static_cast<int>(i);
    const int trees = opts.trees * (part + 1) / parts - opts.trees * part / parts;
    cv::Ptr<cv::ml::RTrees> forest = grow_forest(opts, trees);
    const auto data =
        cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses, cv::noArray(),
                                  cv::noArray(), cv::noArray(), var_type);
    // Parts of RTrees training draw from this thread's cv::theRNG(): seed it for the part
    // and give the thread's state back afterwards.
    cv::RNG& global = cv::theRNG();
    const std::uint64_t saved = global.state;
    const std::uint64_t part_seed = parts == 1 ? seed : core::hash_combine(seed, i);
    global.state = core::mix64(part_seed) | 1;  // a zero state would be replaced by OpenCV's
    bool ok = false;
    try {
      ok = forest->train(data);
    } catch (...) {
      global.state = saved;
      throw;
    }
    global.state = saved;
    if (!ok) throw core::InputError("tree classifier: the forest did not train");
    forests[i] = forest;
  });
  TreeClassifierOptions grown = opts;
  grown.parts = parts;
  return TreePixelClassifier(std::move(forests), grown);
}

cv::Mat TreePixelClassifier::probability(const cv::Mat& bgr) const {
  if (!trained()) throw core::InputError("tree classifier: not trained");
  check_colour_image(bgr, "image");
  const cv::Size small = reduced_size(bgr.size(), opts_.scale);
  cv::Mat image = bgr;
  if (small != bgr.size()) cv::resize(bgr, image, small, 0, 0, cv::INTER_AREA);
  const cv::Mat features = pixel_features(image);
  // Tree by tree over all pixels (a tree's nodes stay in cache); per pixel the leaf values
  // are summed in tree order in double and scaled as RTrees::predict does.
  const int n = features.rows;
  std::vector<double> sum(n, 0.0);
  const FlatNode* nodes = nodes_.data();
  // Eight pixels descend side by side: their loads overlap instead of waiting in turn.
  constexpr int kLanes = 8;
  const int n_lanes = n - n % kLanes;
  for (const int root : roots_) {
    for (int i = 0; i < n_lanes; i += kLanes) {
      const float* f[kLanes];
      int k[kLanes];
      for (int j = 0; j < kLanes; ++j) f[j] = features.ptr<float>(i + j), k[j] = root;
      // Without branches in a lane: a leaf's children are itself (it reads feature 0 and
      // stays), and the comparison picks the child by index. The loop ends after a round in
      // which every lane sat at a leaf, as the descents that stop there.
      bool inner = true;
      while (inner) {
        inner = false;
        for (int j = 0; j < kLanes; ++j) {
          const FlatNode& node = nodes[k[j]];
          const int feature = std::max(node.feature, 0);
          k[j] = node.child[!(f[j][feature] <= node.threshold)];
          inner |= node.feature >= 0;
        }
      }
      for (int j = 0; j < kLanes; ++j) sum[i + j] += nodes[k[j]].value;
    }
    for (int i = n_lanes; i < n; ++i) {
      const float* f = features.ptr<float>(i);
      int k = root;
      while (nodes[k].feature >= 0) {
        k = nodes[k].child[f[nodes[k].feature] <= nodes[k].threshold ? 0 : 1];
      }
      sum[i] += nodes[k].value;
    }
  }
  const float scale = 1.0f / static_cast<float>(roots_.size());
  cv::Mat p(small, CV_32F);
  float* out = p.ptr<float>();  // continuous
  for (int i = 0; i < n; ++i) {
    out[i] = std::clamp(static_cast<float>(sum[i]) * scale, 0.0f, 1.0f);
  }
  if (small == bgr.size()) return p;
  cv::Mat full;
  cv::resize(p, full, bgr.size(), 0, 0, cv::INTER_LINEAR);
  return full;
}

void TreePixelClassifier::write(cv::FileStorage& fs, const std::string& name) const {
  if (!trained()) throw core::InputError("tree classifier: cannot write an untrained classifier");
  fs << name << "{";
  // One forest is written as version 1 wrote it (the same text, so fingerprints of earlier
  // data sets still match), several as version 2.
  const bool single = forests_.size() == 1;
  fs << "format_version" << (single ? 1 : kFormatVersion);
  fs << "feature_count" << kFeatureCount;
  fs << "trees" << opts_.trees;
  fs << "max_depth" << opts_.max_depth;
  fs << "min_node_samples" << opts_.min_node_samples;
  fs << "active_features" << opts_.active_features;
  fs << "samples_per_image" << opts_.samples_per_image;
  fs << "scale" << opts_.scale;
  if (single) {
    fs << "forest"
       << "{";
    forests_[0]->write(fs);
    fs << "}";
  } else {
    fs << "parts" << opts_.parts;
    fs << "forests"
       << "[";
    for (const auto& forest : forests_) {
      fs << "{";
      forest->write(fs);
      fs << "}";
    }
    fs << "]";
  }
  fs << "}";
}

void TreePixelClassifier::write_file(const std::string& path, const std::string& name) const {
  save_file_storage(path, [&](cv::FileStorage& fs) { write(fs, name); });
}

TreePixelClassifier TreePixelClassifier::read_file(const std::string& path,
                                                   const std::string& name) {
  try {
    const cv::FileStorage fs = open_file_storage(path, "tree classifier file");
    return read(fs[name]);
  } catch (const cv::Exception& e) {
    throw core::InputError(path + ": not a tree classifier file (" + e.err + ")");
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw core::InputError(path + ": " + what);
  }
}

TreePixelClassifier TreePixelClassifier::read(const cv::FileNode& node) {
  if (node.empty()) throw core::InputError("tree classifier: the model has no classifier node");
  if (!node.isMap()) {
    throw core::InputError("tree classifier: model node '" + node.name() + "' is not a map");
  }
  const int version = read_int(node, "format_version");
  if (version != 1 && version != kFormatVersion) {
    throw core::InputError("tree classifier: model format version " + std::to_string(version) +
                           ", this build reads 1 and " + std::to_string(kFormatVersion));
  }
  const int features = read_int(node, "feature_count");
  if (features != kFeatureCount) {
    throw core::InputError("tree classifier: model has " + std::to_string(features) +
                           " features per pixel, this build computes " +
                           std::to_string(kFeatureCount));
  }
  TreeClassifierOptions opts;
  opts.trees = read_int(node, "trees");
  opts.max_depth = read_int(node, "max_depth");
  opts.min_node_samples = read_int(node, "min_node_samples");
  opts.active_features = read_int(node, "active_features");
  opts.samples_per_image = read_int(node, "samples_per_image");
  opts.scale = read_real(node, "scale");
  opts.parts = version == 1 ? 1 : read_int(node, "parts");
  check_options(opts);
  // Version 1 holds its one forest under "forest", version 2 a sequence under "forests".
  std::vector<cv::FileNode> forest_nodes;
  if (version == 1) {
    forest_nodes.push_back(node["forest"]);
  } else {
    const cv::FileNode seq = node["forests"];
    if (seq.empty() || !seq.isSeq()) {
      throw core::InputError("tree classifier: model node '" + node.name() +
                             "' has no sequence 'forests'");
    }
    for (const cv::FileNode& f : seq) forest_nodes.push_back(f);
  }
  std::vector<cv::Ptr<cv::ml::RTrees>> forests;
  for (const cv::FileNode& forest_node : forest_nodes) {
    if (forest_node.empty() || !forest_node.isMap()) {
      throw core::InputError("tree classifier: model node '" + node.name() + "' has no forest");
    }
    cv::Ptr<cv::ml::RTrees> forest = cv::ml::RTrees::create();
    try {
      forest->read(forest_node);
    } catch (const cv::Exception& e) {
      throw core::InputError("tree classifier: malformed forest in '" + node.name() +
                             "': " + e.what());
    }
    forests.push_back(forest);
  }
  try {
    return TreePixelClassifier(std::move(forests), opts);
  } catch (const core::InputError& e) {
    throw core::InputError(std::string(e.what()) + " (model node '" + node.name() + "')");
  }
}

}  // namespace thicket::perception
