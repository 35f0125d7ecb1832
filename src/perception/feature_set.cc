#include "thicket/perception/feature_set.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/perception/flow_features.h"
#include "thicket/perception/tree_features.h"

namespace thicket::perception {

void describe(core::ConfigSchema& s, const std::string& p, FeatureOptions& o) {
  describe(s, p + ".flow", o.flow);
  describe(s, p + ".radon", o.radon);
  describe(s, p + ".structure_tensor", o.structure_tensor);
  describe(s, p + ".laws", o.laws);
  describe(s, p + ".hog", o.hog);
}

const std::vector<std::string>& feature_group_names() {
  static const std::vector<std::string> names{"flow", "radon", "structure_tensor",
                                              "laws", "hog",   "tree"};
  return names;
}

std::vector<std::string> parse_feature_groups(const std::string& text) {
  if (text == "all") return feature_group_names();
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string name; std::getline(ss, name, ',');) {
    const auto& all = feature_group_names();
    if (std::find(all.begin(), all.end(), name) == all.end()) {
      throw core::InputError("feature group '" + name +
                             "': expected all or a comma list of flow, radon, "
                             "structure_tensor, laws, hog, tree");
    }
    if (std::find(out.begin(), out.end(), name) != out.end()) {
      throw core::InputError("feature group '" + name + "' is listed twice");
    }
    out.push_back(name);
  }
  if (out.empty()) throw core::InputError("no feature group given");
  return out;
}

std::unique_ptr<FeatureGroup> make_feature_group(
    const std::string& name, const FeatureOptions& o,
    std::shared_ptr<const TreePixelClassifier> tree_classifier) {
  if (name == "flow") return std::make_unique<FlowFeatures>(o.flow);
  if (name == "radon") return std::make_unique<RadonFeatures>(o.radon);
  if (name == "structure_tensor")
    return std::make_unique<StructureTensorFeatures>(o.structure_tensor);
  if (name == "laws") return std::make_unique<LawsFeatures>(o.laws);
  if (name == "hog") return std::make_unique<HogFeatures>(o.hog);
  if (name == "tree") {
    if (!tree_classifier) {
      throw core::InputError("feature group 'tree' needs a trained tree classifier");
    }
    return std::make_unique<TreeFeatures>(std::move(tree_classifier));
  }
  throw core::InputError("unknown feature group '" + name + "'");
}

FeatureExtractor::FeatureExtractor(const std::vector<std::string>& groups,
                                   const FeatureOptions& opts,
                                   std::shared_ptr<const TreePixelClassifier> tree_classifier) {
  if (groups.empty()) throw core::InputError("feature extractor: no feature group");
  for (const auto& name : groups) {
    groups_.push_back(make_feature_group(name, opts, tree_classifier));
    layout_.push_back({name, dims_, groups_.back()->dims()});
    dims_ += groups_.back()->dims();
  }
  static const std::vector<std::string> by_cost{"flow", "tree", "radon", "structure_tensor",
                                                "laws", "hog"};
  auto rank = [&](int i) {
    return std::find(by_cost.begin(), by_cost.end(), layout_[i].name) - by_cost.begin();
  };
  for (int i = 0; i < static_cast<int>(groups_.size()); ++i) schedule_.push_back(i);
  std::stable_sort(schedule_.begin(), schedule_.end(),
                   [&](int a, int b) { return rank(a) < rank(b); });
}

bool FeatureExtractor::uses_previous_frame() const {
  return std::any_of(groups_.begin(), groups_.end(),
                     [](const auto& g) { return g->uses_previous_frame(); });
}

cv::Mat FeatureExtractor::compute(const FeatureFrame& frame, const PatchGrid& grid,
                                  std::vector<double>* group_ms) const {
  cv::Mat out(grid.patch_count(), dims_, CV_32F);
  if (group_ms) group_ms->assign(groups_.size(), 0.0);
  // The groups, costliest first, to OpenCV's threads as each is free (cv::setNumThreads; 0
  // runs them in turn here). A group's own OpenCV calls then run on its task's thread.
  std::vector<std::exception_ptr> errors(groups_.size());
  core::opencv_pull(static_cast<int>(groups_.size()), [&](int k) {
    const int i = schedule_[static_cast<std::size_t>(k)];
    try {
      cv::Mat block;
      const auto t0 = std::chrono::steady_clock::now();
      groups_[i]->compute(frame, grid, block);
      if (group_ms) {
        (*group_ms)[i] =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
      }
      CV_Assert(block.rows == grid.patch_count() && block.cols == layout_[i].dims);
      block.copyTo(out.colRange(layout_[i].offset, layout_[i].offset + layout_[i].dims));
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

}  // namespace thicket::perception
