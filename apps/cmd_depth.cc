// thicket depth train | eval | predict: the monocular depth predictor on data sets from
// `thicket dataset generate` (apps/dataset.h) and on image pairs.
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "commands.h"
#include "dataset.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/core/progress.h"
#include "thicket/perception/depth_metrics.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/tree_features.h"

namespace thicket::app {
namespace fs = std::filesystem;
using nlohmann::json;
using perception::RowMatrixXf;

Split split_rows(const cv::Mat& x, const cv::Mat& y, int patches,
                 const std::vector<bool>& held_out_frame) {
  std::vector<int> train, val;
  for (int r = 0; r < x.rows; ++r) {
    const float label = y.at<float>(r);
    if (!std::isfinite(label) || label <= 0) continue;
    (held_out_frame[static_cast<std::size_t>(r / patches)] ? val : train).push_back(r);
  }
  Split s;
  auto take = [&](const std::vector<int>& rows, RowMatrixXf& xo, Eigen::VectorXf& yo) {
    xo.resize(static_cast<Eigen::Index>(rows.size()), x.cols);
    yo.resize(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::copy(x.ptr<float>(rows[i]), x.ptr<float>(rows[i]) + x.cols,
                xo.row(static_cast<Eigen::Index>(i)).data());
      yo[static_cast<Eigen::Index>(i)] = y.at<float>(rows[i]);
    }
  };
  take(train, s.x_train, s.y_train);
  take(val, s.x_val, s.y_val);
  return s;
}

perception::FeatureLayout layout_of(const DatasetManifest& m,
                                    const std::vector<std::string>& names) {
  perception::FeatureLayout l;
  l.width_px = m.width_px;
  l.height_px = m.height_px;
  l.patch_px = m.patch_px;
  int offset = 0;
  for (const auto& name : names) {
    for (const auto& g : m.groups) {
      if (g.name == name) {
        l.groups.push_back({name, offset, g.dims});
        offset += g.dims;
      }
    }
  }
  return l;
}

std::vector<bool> held_out_frames(const DatasetManifest& m) {
  // Held out: the last tenth of the forests (whole forests, so that neighbouring frames of
  // one flight are not on both sides); a one-forest set holds out its last tenth of frames.
  std::vector<bool> held_out(static_cast<std::size_t>(m.frames), false);
  const int val_worlds = std::max(1, m.worlds / 10);
  for (int f = 0; f < m.frames; ++f) {
    held_out[static_cast<std::size_t>(f)] = m.worlds >= 2
                                                ? m.frame_info[f].world >= m.worlds - val_worlds
                                                : f >= m.frames - std::max(1, m.frames / 10);
  }
  return held_out;
}

namespace {

bool has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

json metrics_json(const perception::DepthMetrics& d) {
  json j;
  j["count"] = d.count;
  j["rmse_m"] = d.rmse_m;
  j["abs_rel"] = d.abs_rel;
  j["log10"] = d.log10;
  j["delta_1_25"] = d.delta_1_25;
  j["near_miss_rate"] = std::isfinite(d.near_miss_rate) ? json(d.near_miss_rate) : json(nullptr);
  j["near_count"] = d.near_count;
  for (const auto& b : d.per_bin) {
    j["per_bin"].push_back({{"min_m", b.min_m},
                            {"max_m", b.max_m},
                            {"count", b.count},
                            {"rmse_m", b.rmse_m},
                            {"mean_error_m", b.mean_error_m}});
  }
  return j;
}

std::string fmt(double v, int digits = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

}  // namespace

void cmd_depth_train(const Settings& s, const Common& c, const std::string& data,
                     const std::string& regressor, const std::string& groups_text) {
  const auto names = perception::parse_feature_groups(groups_text);  // before any file is read
  const DatasetManifest m = read_manifest(data);
  auto opts = s.depth;
  if (!regressor.empty()) {
    if (regressor != "linear" && regressor != "cls") {
      throw core::InputError("--regressor " + regressor + ": expected linear or cls");
    }
    opts.regressor.kind = core::enum_from_name<perception::RegressorKind>(regressor, "--regressor");
  }
  say(c, "loading " + std::to_string(m.frames) + " frames of " + data);
  const cv::Mat x = load_features(data, m, names);
  const cv::Mat y = load_labels(data, m, "labels.bin");
  const Split split = split_rows(x, y, m.patches(), held_out_frames(m));
  if (split.x_train.rows() == 0 || split.x_val.rows() == 0) {
    throw core::InputError(data + ": too few labelled patches to train and hold out");
  }
  std::shared_ptr<const perception::TreePixelClassifier> tree;
  if (has(names, "tree")) {
    const std::string path = (fs::path(data) / "tree_classifier.yml").string();
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) throw core::InputError(path + ": cannot open");
    tree = std::make_shared<const perception::TreePixelClassifier>(
        perception::TreePixelClassifier::read(fs["tree_classifier"]));
  }
  say(c, "fitting " + core::enum_name(opts.regressor.kind) + " on " +
             std::to_string(split.x_train.rows()) + " patches x " + std::to_string(x.cols) +
             " features, holding out " + std::to_string(split.x_val.rows()));
  perception::FitReport report;
  const auto model = perception::DepthModel::train(
      layout_of(m, names), split.x_train, split.y_train, split.x_val, split.y_val, opts, tree,
      &report, [&](const perception::IterationLoss& it) {
        say(c, "  iteration " + std::to_string(it.iteration) + ": train rmse " +
                   fmt(it.train_rmse, 4) + ", held-out rmse " + fmt(it.validation_rmse, 4) + " (" +
                   core::enum_name(opts.target) + ")");
      });
  const fs::path out = c.out.empty() ? fs::path("model.yml") : fs::path(c.out);
  core::StagedOutput staged(out.has_parent_path() ? out.parent_path() : fs::path("."));
  model.save(staged.stage(out.filename().string()).string());
  staged.commit();
  const auto held = perception::depth_metrics(model.predict_rows(split.x_val), split.y_val);
  say(c, "kept " + std::to_string(report.kept_iterations) + " iteration(s) (" + report.stop_reason +
             "); held-out rmse " + fmt(held.rmse_m) + " m, abs rel " + fmt(held.abs_rel) +
             "; fit " + fmt(report.total_s, 1) + " s");
  say(c, "wrote " + out.string());
}

void cmd_depth_eval(const Settings& s, const Common& c, const std::string& model_path,
                    const std::string& data) {
  (void)s;
  const auto model = perception::DepthModel::load(model_path);
  const DatasetManifest m = read_manifest(data);
  const auto& l = model.layout();
  if (m.width_px != l.width_px || m.height_px != l.height_px || m.patch_px != l.patch_px) {
    throw core::InputError(data + ": frames are " + std::to_string(m.width_px) + "x" +
                           std::to_string(m.height_px) + " with " + std::to_string(m.patch_px) +
                           " px patches; " + model_path + " wants " + std::to_string(l.width_px) +
                           "x" + std::to_string(l.height_px) + " with " +
                           std::to_string(l.patch_px));
  }
  const auto names = l.names();
  std::vector<cv::Mat> blocks;
  for (const auto& g : l.groups) {
    if (g.name == "tree" && tree_fingerprint(*model.tree_classifier()) != m.tree_fingerprint) {
      // The set's tree features come from another classifier: compute the model's.
      const perception::TreeFeatures group(model.tree_classifier());
      const perception::PatchGrid grid(m.width_px, m.height_px, {m.patch_px});
      cv::Mat rows(m.frames * m.patches(), group.dims(), CV_32F);
      core::Progress progress("tree features (model's classifier)",
                              static_cast<std::size_t>(m.frames), !c.quiet);
      for (int f = 0; f < m.frames; ++f) {
        const cv::Mat prev = core::read_color_image(image_path(data, f, "_prev").string());
        const cv::Mat cur = core::read_color_image(image_path(data, f, "").string());
        cv::Mat block;
        group.compute(perception::make_feature_frame(prev, cur), grid, block);
        block.copyTo(rows.rowRange(f * m.patches(), (f + 1) * m.patches()));
        progress.advance();
      }
      blocks.push_back(rows);
    } else {
      blocks.push_back(load_features(data, m, {g.name}));
    }
    if (blocks.back().cols != g.dims) {
      throw core::InputError(data + ": group " + g.name + " has " +
                             std::to_string(blocks.back().cols) + " features, " + model_path +
                             " was trained with " + std::to_string(g.dims));
    }
  }
  cv::Mat x;
  cv::hconcat(blocks, x);
  const cv::Mat y = load_labels(data, m, "labels_groundtruth.bin");
  const Split all = split_rows(x, y, m.patches(), std::vector<bool>(m.frames, false));
  if (all.x_train.rows() == 0) throw core::InputError(data + ": no labelled patch");
  const auto in = model.interpret_rows(all.x_train);
  perception::DepthMetricOptions mo;
  mo.max_depth_m = m.max_depth_m;
  json j;
  j["model"] = model_path;
  j["data"] = data;
  j["regressor"] = model.regressor().type();
  j["groups"] = names;
  j["patches"] = all.x_train.rows();
  const std::pair<const char*, const Eigen::VectorXf*> interpretations[] = {
      {"nominal", &in.nominal}, {"near", &in.near}, {"far", &in.far}};
  for (const auto& [name, v] : interpretations) {
    const auto d = perception::depth_metrics(*v, all.y_train, mo);
    j[name] = metrics_json(d);
    say(c, std::string(name) + ": rmse " + fmt(d.rmse_m) + " m, abs rel " + fmt(d.abs_rel) +
               ", log10 " + fmt(d.log10) + ", delta<1.25 " + fmt(d.delta_1_25) +
               ", near-miss rate " + fmt(d.near_miss_rate));
  }
  const fs::path out = c.out.empty() ? fs::path("metrics.json") : fs::path(c.out);
  core::StagedOutput staged(out.has_parent_path() ? out.parent_path() : fs::path("."));
  {
    std::ofstream file(staged.stage(out.filename().string()));
    file << j.dump(2) << "\n";
    file.close();
    if (!file) throw core::InputError(out.string() + ": cannot write");
  }
  staged.commit();
  say(c, "wrote " + out.string());
}

void cmd_depth_predict(const Settings& s, const Common& c, const std::string& model_arg,
                       const std::string& prev_path, const std::string& image_path_arg,
                       double budget_ms) {
  if (budget_ms < 0) budget_ms = s.depth.budget_ms;  // not given: perception.depth.budget_ms
  std::string model_path = model_arg;
  if (fs::is_directory(model_arg)) {
    // A selection folder (features select): the longest prefix within the budget.
    const PrefixChoice choice = choose_prefix(model_arg, budget_ms);
    model_path = choice.model_path;
    say(c, "budget " + (budget_ms > 0 ? fmt(budget_ms, 1) + " ms" : std::string("unlimited")) +
               ": prefix " + std::to_string(choice.prefix) + " (" + fmt(choice.cumulative_ms, 1) +
               " ms measured), " + model_path);
  } else if (budget_ms > 0) {
    throw core::InputError("a budget of " + fmt(budget_ms, 1) + " ms needs --model to be a " +
                           "selection folder (thicket features select), not the model file " +
                           model_arg);
  }
  const perception::DepthPredictor predictor(perception::DepthModel::load(model_path), s.features);
  const cv::Mat prev = core::read_color_image(prev_path);
  const cv::Mat image = core::read_color_image(image_path_arg);
  std::vector<double> ms;
  const auto maps = predictor.predict(prev, image, &ms);
  const double max_m = s.depth.max_depth_m;
  core::StagedOutput out(c.out.empty() ? fs::path("depth") : fs::path(c.out));
  const std::pair<const char*, const cv::Mat*> named[] = {
      {"nominal", &maps.nominal}, {"near", &maps.near}, {"far", &maps.far}};
  cv::Mat nominal_colour;
  for (const auto& [name, map] : named) {
    cv::Mat full;  // each patch's depth over its pixels
    cv::resize(*map, full, image.size(), 0, 0, cv::INTER_NEAREST);
    const cv::Mat colour = core::colorize_depth(full, max_m);
    core::write_pfm(out.stage(std::string(name) + ".pfm").string(), full);
    core::write_image(out.stage(std::string(name) + ".png").string(), colour);
    if (std::string(name) == "nominal") nominal_colour = colour;
  }
  cv::Mat overlay;
  cv::addWeighted(image, 0.55, nominal_colour, 0.45, 0.0, overlay);
  core::write_image(out.stage("overlay.png").string(), overlay);
  out.commit();
  std::string timing;
  for (std::size_t i = 0; i < ms.size(); ++i) {
    timing += (i ? ", " : "") + predictor.model().layout().groups[i].name + " " + fmt(ms[i], 1);
  }
  say(c, "features (ms): " + timing);
  say(c, "wrote " + out.dir().string() + "/{nominal,near,far}.{pfm,png}, overlay.png");
}

}  // namespace thicket::app
