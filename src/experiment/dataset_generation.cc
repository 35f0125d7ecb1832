#include "thicket/experiment/dataset_generation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/matrix_io.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/output.h"
#include "thicket/core/parallel.h"
#include "thicket/core/progress.h"
#include "thicket/experiment/dataset.h"
#include "thicket/perception/feature_set.h"
#include "thicket/perception/patch_labels.h"
#include "thicket/perception/stereo.h"
#include "thicket/perception/tree_features.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/training_flight.h"
#include "thicket/world/world_file.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

namespace {

// Runs body(i) for i in [0, n) on as many threads as OpenCV would use, OpenCV itself
// sequential inside each; the first exception is rethrown.
template <typename Body>
void parallel_items(int n, const Body& body) {
  const int workers = cv::getNumThreads();
  const core::OpenCvThreads sequential(0);
  core::parallel_for(static_cast<std::size_t>(n), workers,
                     [&](std::size_t i) { body(static_cast<int>(i)); });
}

// Encoded in memory and written by core::write_file, which reports every failed write.
void write_png(const fs::path& path, const cv::Mat& image) {
  core::write_image(path.string(), image, ".png");
}

// Stereo labels: SGBM on the rendered pair, unknown (NaN) where it finds no match.
cv::Mat stereo_depth(const render::StereoFrame& pair, const core::PinholeCamera& cam,
                     const perception::StereoOptions& opts) {
  const cv::Mat disparity = perception::compute_disparity(pair.left.bgr, pair.right.bgr, opts);
  return perception::disparity_to_depth(disparity, cam.intrinsics().fx_px, pair.baseline_m, 0.0,
                                        perception::NoMatch::kNaN);
}

// The pixel classifier of the tree group, trained on the class masks of
// sim.dataset.tree_training_frames frames spread evenly over the set.
std::shared_ptr<const perception::TreePixelClassifier> train_tree_classifier(
    const Settings& s, const fs::path& dir, int frames,
    const std::function<void(const std::string&)>& say) {
  const int tree_frames = std::min(frames, s.dataset.tree_training_frames);
  std::vector<cv::Mat> images, masks;
  for (int k = 0; k < tree_frames; ++k) {
    const int f = static_cast<int>(static_cast<long>(k) * frames / tree_frames);
    images.push_back(core::read_color_image(image_path(dir, f, "").string()));
    const cv::Mat classes =
        core::read_image(image_path(dir, f, "_classes").string(), core::ImageMode::kUnchanged);
    masks.push_back(classes <= static_cast<int>(render::PixelClass::kBranch));
  }
  say("training the tree classifier on " + std::to_string(tree_frames) + " frames");
  return std::make_shared<const perception::TreePixelClassifier>(
      perception::TreePixelClassifier::train(
          images, masks, s.tree_classifier,
          static_cast<std::uint64_t>(s.dataset.tree_training_seed)));
}

// The front camera's motion between the two poses of a pair, dt_s apart.
render::CameraMotion pair_motion(const sim::FramePairPoses& poses, double dt_s,
                                 const core::Pose& T_body_camera) {
  const core::Vec3 v_world =
      (poses.T_world_body.translation() - poses.T_world_body_prev.translation()) / dt_s;
  const Eigen::AngleAxisd turn(poses.T_world_body_prev.linear().transpose() *
                               poses.T_world_body.linear());
  return render::camera_motion(poses.T_world_body, v_world, turn.axis() * turn.angle() / dt_s,
                               T_body_camera);
}

}  // namespace

fs::path generate_dataset(const Settings& s, int frames, const std::string& labels,
                          const std::vector<std::string>& groups, std::uint64_t seed,
                          const fs::path& out_dir, const DatasetLog& log) {
  const auto say = [&](const std::string& line) {
    if (log.say) log.say(line);
  };
  // Each frame's labels and truths stay in memory until the set is written (2.4 KB a frame
  // at 320x240): a million frames hold 2.4 GB; the features go to files as they are made.
  constexpr int kMaxFrames = 1'000'000;
  if (frames < 1 || frames > kMaxFrames) {
    throw core::InputError("--frames " + std::to_string(frames) + ": must be in [1, " +
                           std::to_string(kMaxFrames) + "]");
  }
  if (labels != "groundtruth" && labels != "stereo") {
    throw core::InputError("--labels " + labels + ": expected groundtruth or stereo");
  }
  const auto illuminations = split_list(s.dataset.illuminations);
  if (illuminations.empty()) throw core::InputError("sim.dataset.illuminations: empty list");
  for (const auto& name : illuminations) render::illumination_preset(name);  // throws if unknown
  // Each density replaces world.generator.density_per_m2, whose own check it bypasses.
  for (const double density : s.dataset.densities_per_m2) {
    auto gen = s.generator;
    gen.density_per_m2 = density;
    if (!world::ForestGenerator::density_fits(gen)) {
      throw core::InputError("sim.dataset.densities_per_m2: " + std::to_string(density) +
                             " trees per m^2 is too high for the diameters and min_gap_m of "
                             "world.generator to fit");
    }
  }

  core::StagedFolder folder(out_dir, "manifest.json");
  const fs::path dir = folder.path();
  fs::create_directories(dir / "images");
  fs::create_directories(dir / "features");

  const core::PinholeCamera cam(s.front_camera);
  const perception::PatchGrid grid(cam.width(), cam.height(), s.stack.depth_grid);
  const int patches = grid.patch_count();
  // The groups asked for, in the canonical order; the tree group comes after the others
  // (its classifier is trained on the rendered frames first).
  std::vector<std::string> cached;
  for (const auto& name : perception::feature_group_names()) {
    if (name != "tree" && std::find(groups.begin(), groups.end(), name) != groups.end()) {
      cached.push_back(name);
    }
  }
  const bool with_tree = std::find(groups.begin(), groups.end(), "tree") != groups.end();
  if (cached.empty() && !with_tree) throw core::InputError("--groups: no feature group given");
  // No extractor when the tree group is the only one.
  const auto make_extractor = [&] {
    return cached.empty() ? nullptr
                          : std::make_unique<perception::FeatureExtractor>(cached, s.features);
  };
  const auto probe = make_extractor();

  const int per_world = s.dataset.frames_per_world;
  const int worlds = (frames + per_world - 1) / per_world;
  DatasetManifest m;
  m.frames = frames;
  m.worlds = worlds;
  m.width_px = cam.width();
  m.height_px = cam.height();
  m.patch_px = grid.patch_px();
  m.labels = labels;
  m.max_depth_m = s.stack.depth_labels.max_depth_m;
  m.seed = seed;
  m.camera_profile = s.render.camera.profile;
  m.frame_info.resize(static_cast<std::size_t>(frames));
  cv::Mat label_rows(frames, patches, CV_32F), truth_rows(frames, patches, CV_32F);
  // Features go to their files frame by frame (positional writes), never whole in memory.
  std::vector<std::unique_ptr<core::FloatMatrixWriter>> group_files;
  for (std::size_t g = 0; g < cached.size(); ++g) {
    group_files.push_back(std::make_unique<core::FloatMatrixWriter>(
        feature_path(dir, cached[g]).string(), static_cast<std::int64_t>(frames) * patches,
        probe->layout()[g].dims));
  }

  say("rendering " + std::to_string(frames) + " frame pairs in " + std::to_string(worlds) +
      " forests (" + labels + " labels) into " + folder.target().string());
  std::mutex progress_mu;
  {
    core::Progress progress("render + features", static_cast<std::size_t>(frames), log.progress);
    parallel_items(worlds, [&](int w) {
      const std::uint64_t seed_w = core::hash_cell(seed, w, 0x7733);
      const auto& densities = s.dataset.densities_per_m2;
      const double density = densities[static_cast<std::size_t>(w) % densities.size()];
      const std::string& illumination =
          illuminations[(static_cast<std::size_t>(w) / densities.size()) % illuminations.size()];
      world::WorldSpec spec;
      spec.seed = seed_w;
      // Flights stay in the strip; the forest reaches 40 m beyond it, so that the camera
      // never looks out of the forest.
      const world::Rect strip{0, -0.5 * s.dataset.world_width_m, s.dataset.world_length_m,
                              0.5 * s.dataset.world_width_m};
      constexpr double kForestMarginM = 40.0;
      spec.extent = {strip.min_x - 10.0, strip.min_y - kForestMarginM, strip.max_x + kForestMarginM,
                     strip.max_y + kForestMarginM};
      spec.ground = s.ground;
      spec.tree_shape = s.tree;
      auto gen = s.generator;
      gen.density_per_m2 = density;
      spec.stems = world::ForestGenerator(gen, seed_w).stems_in(spec.extent);
      const world::Forest forest = world::build_forest(spec);
      auto ropts = s.render;
      ropts.illumination = illumination;
      const render::Renderer renderer(ropts);
      const render::CameraProfile profile(ropts.camera);
      const double pair_dt_s = 1.0 / s.training_flight.camera_rate_hz;
      const auto extractor = make_extractor();
      core::Rng rng(seed_w ^ 0x5eed);
      const int first = w * per_world;
      const int n = std::min(per_world, frames - first);
      const auto poses = sim::plan_training_flight(forest, strip, n, s.training_flight, rng);
      for (int i = 0; i < n; ++i) {
        const int f = first + i;
        render::Frame prev =
            renderer.render(forest, cam, poses[i].T_world_body_prev * cam.T_body_camera());
        // What the camera delivers (render.camera); labels stay the renderer's depth.
        const render::CameraMotion motion = pair_motion(poses[i], pair_dt_s, cam.T_body_camera());
        const auto seen = [&](const render::Frame& ideal, int which) {
          return profile.apply(ideal.bgr, ideal.depth_m, cam, motion,
                               core::hash_cell(seed_w, i, which));
        };
        prev.bgr = seen(prev, 0);
        const core::Pose T_world_camera = poses[i].T_world_body * cam.T_body_camera();
        render::Frame cur;
        cv::Mat label_depth;
        if (labels == "stereo") {
          auto pair = renderer.render_stereo(forest, cam, T_world_camera);
          pair.left.bgr = seen(pair.left, 1);
          pair.right.bgr = seen(pair.right, 2);
          cur = pair.left;
          label_depth = stereo_depth(pair, cam, s.stereo);
        } else {
          cur = renderer.render(forest, cam, T_world_camera);
          cur.bgr = seen(cur, 1);
          label_depth = cur.depth_m;
        }
        write_png(image_path(dir, f, "_prev"), prev.bgr);
        write_png(image_path(dir, f, ""), cur.bgr);
        write_png(image_path(dir, f, "_classes"), cur.classes);
        const auto truth = perception::patch_depth_labels(cur.depth_m, grid, s.stack.depth_labels);
        const auto lab = labels == "stereo" ? perception::patch_depth_labels(label_depth, grid,
                                                                             s.stack.depth_labels)
                                            : truth;
        std::copy(truth.begin(), truth.end(), truth_rows.ptr<float>(f));
        std::copy(lab.begin(), lab.end(), label_rows.ptr<float>(f));
        const cv::Mat feats =
            extractor ? extractor->compute(perception::make_feature_frame(prev.bgr, cur.bgr), grid)
                      : cv::Mat();
        for (std::size_t g = 0; g < group_files.size(); ++g) {
          const auto& slice = extractor->layout()[g];
          const cv::Mat part = feats.colRange(slice.offset, slice.offset + slice.dims).clone();
          group_files[g]->write_rows(static_cast<std::int64_t>(f) * patches, patches,
                                     part.ptr<float>());
        }
        m.frame_info[static_cast<std::size_t>(f)] = {w, density, illumination, poses[i].speed_m_s};
        std::lock_guard<std::mutex> lock(progress_mu);
        progress.advance();
      }
    });
  }

  for (std::size_t g = 0; g < group_files.size(); ++g) {
    group_files[g]->close();
    m.groups.push_back({cached[g], 0, probe->layout()[g].dims});
  }
  if (with_tree) {
    // The tree classifier learns wood (trunk and branch) from class masks of evenly spread
    // frames; its features are then computed for every frame.
    const auto tree = train_tree_classifier(s, dir, frames, say);
    const perception::TreeFeatures tree_group(tree);
    core::FloatMatrixWriter tree_file(feature_path(dir, "tree").string(),
                                      static_cast<std::int64_t>(frames) * patches,
                                      tree_group.dims());
    core::Progress progress("tree features", static_cast<std::size_t>(frames), log.progress);
    parallel_items(frames, [&](int f) {
      // The tree group looks at the current frame only.
      const cv::Mat cur = core::read_color_image(image_path(dir, f, "").string());
      cv::Mat block;
      tree_group.compute(perception::make_feature_frame(cur), grid, block);
      const cv::Mat rows = block.isContinuous() ? block : block.clone();
      tree_file.write_rows(static_cast<std::int64_t>(f) * patches, patches, rows.ptr<float>());
      std::lock_guard<std::mutex> lock(progress_mu);
      progress.advance();
    });
    tree_file.close();
    m.groups.push_back({"tree", 0, tree_group.dims()});
    tree->write_file((dir / "tree_classifier.yml").string(), "tree_classifier");
    m.tree_fingerprint = tree_fingerprint(*tree);
  }
  core::write_float_matrix((dir / "labels.bin").string(), label_rows);
  core::write_float_matrix((dir / "labels_groundtruth.bin").string(), truth_rows);
  write_manifest(dir / "manifest.json", m);
  folder.commit();
  const int labelled = cv::countNonZero(label_rows == label_rows);  // NaN != NaN
  say("wrote " + folder.target().string() + ": " + std::to_string(frames) + " pairs, " +
      std::to_string(labelled) + " of " + std::to_string(frames * patches) + " patches labelled");
  return folder.target();
}

}  // namespace thicket::experiment
