// Frame pairs of the simulated forest shared by the perception benchmarks: 24 pairs along a
// training flight at one tree per 36 m^2 (320x240), and a tree classifier trained on their
// class masks. Rendered once per benchmark program (inline functions: one static each).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "thicket/perception/depth_model.h"
#include "thicket/perception/patch_labels.h"
#include "thicket/perception/tree_classifier.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/training_flight.h"
#include "thicket/world/world_file.h"

namespace thicket::bench {

// The feature groups of `make run`'s model (the Makefile's MODEL_GROUPS): the budgeted prefix
// of the feature selection.
inline const std::vector<std::string> kMakeRunGroups{"hog", "laws", "structure_tensor", "radon",
                                                     "tree"};

struct BenchPair {
  cv::Mat prev, cur, depth_m, classes;
};

inline const std::vector<BenchPair>& bench_pairs() {
  static const std::vector<BenchPair> data = [] {
    world::WorldSpec spec;
    spec.seed = 21;
    spec.extent = {0, -15, 80, 15};
    spec.stems = world::ForestGenerator(world::ForestGeneratorOptions{}, 21).stems_in(spec.extent);
    const world::Forest forest = world::build_forest(spec);
    const render::Renderer renderer{render::RenderOptions{}};
    core::CameraOptions co;
    co.mount_xyz_m = {0.1, 0, 0};
    const core::PinholeCamera cam(co);
    core::Rng rng(4);
    std::vector<BenchPair> out;
    for (const auto& p : sim::plan_training_flight(forest, spec.extent, 24, {}, rng)) {
      const auto prev = renderer.render(forest, cam, p.T_world_body_prev * cam.T_body_camera());
      const auto cur = renderer.render(forest, cam, p.T_world_body * cam.T_body_camera());
      out.push_back({prev.bgr, cur.bgr, cur.depth_m, cur.classes});
    }
    return out;
  }();
  return data;
}

inline std::shared_ptr<const perception::TreePixelClassifier> bench_tree_classifier() {
  static const auto tree = [] {
    std::vector<cv::Mat> images, masks;
    for (const auto& p : bench_pairs()) {
      images.push_back(p.cur);
      masks.push_back(p.classes <= 1);  // trunk and branch
    }
    return std::make_shared<const perception::TreePixelClassifier>(
        perception::TreePixelClassifier::train(images, masks, {}, 5));
  }();
  return tree;
}

// A CLS depth model of `groups` trained on the bench's frames (the first three quarters of
// the patches; the rest holds out for the error table). Its weights do not change its cost.
inline perception::DepthModel bench_depth_model(const std::vector<std::string>& groups) {
  const perception::FeatureExtractor ex(groups, {}, bench_tree_classifier());
  const perception::PatchGrid grid(320, 240);
  perception::RowMatrixXf x(static_cast<Eigen::Index>(bench_pairs().size()) * grid.patch_count(),
                            ex.dims());
  Eigen::VectorXf y(x.rows());
  Eigen::Index r = 0;
  for (const auto& pair : bench_pairs()) {
    const cv::Mat f = ex.compute(perception::make_feature_frame(pair.prev, pair.cur), grid);
    const auto labels = perception::patch_depth_labels(pair.depth_m, grid);
    for (int k = 0; k < f.rows; ++k, ++r) {
      std::copy(f.ptr<float>(k), f.ptr<float>(k) + f.cols, x.row(r).data());
      y[r] = labels[static_cast<std::size_t>(k)];
    }
  }
  const perception::FeatureLayout layout{320, 240, grid.patch_px(), ex.layout()};
  const Eigen::Index n = x.rows() * 3 / 4;
  return perception::DepthModel::train(layout, x.topRows(n), y.head(n), x.bottomRows(x.rows() - n),
                                       y.tail(x.rows() - n), {}, bench_tree_classifier());
}

}  // namespace thicket::bench
