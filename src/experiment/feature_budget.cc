#include "thicket/experiment/feature_budget.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "thicket/core/enum_names.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/core/output.h"
#include "thicket/core/progress.h"
#include "thicket/core/statistics.h"
#include "thicket/experiment/dataset.h"
#include "thicket/experiment/selection_folder.h"
#include "thicket/experiment/training_split.h"
#include "thicket/perception/depth_metrics.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/feature_selection.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using nlohmann::json;
using perception::RowMatrixXf;

namespace {

std::string fmt(double v, int digits = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::shared_ptr<const perception::TreePixelClassifier> read_tree(const fs::path& data) {
  const std::string path = (data / "tree_classifier.yml").string();
  return std::make_shared<const perception::TreePixelClassifier>(
      perception::TreePixelClassifier::read_file(path, "tree_classifier"));
}

// CPU time of the calling thread (ms): with OpenCV on one thread it is a group's cost, and
// unlike wall time it does not grow when other jobs share the cores.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

// Columns `groups` (slices of x) side by side, in the given order.
RowMatrixXf columns(const RowMatrixXf& x, const std::vector<perception::GroupSlice>& groups) {
  int d = 0;
  for (const auto& g : groups) d += g.dims;
  RowMatrixXf out(x.rows(), d);
  int at = 0;
  for (const auto& g : groups) {
    out.middleCols(at, g.dims) = x.middleCols(g.offset, g.dims);
    at += g.dims;
  }
  return out;
}

// Held-out error against cumulative time, the groups named along the curve.
cv::Mat plot_sequence(const std::string& title, double constant_rmse,
                      const std::vector<perception::SelectionStep>& steps,
                      const std::vector<double>& rmse) {
  const int w = 900, h = 560, left = 80, right = 40, top = 60, bottom = 70;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const double x_max = steps.back().cumulative_ms * 1.08;
  double y_lo = constant_rmse, y_hi = constant_rmse;
  for (const double r : rmse) {
    y_lo = std::min(y_lo, r);
    y_hi = std::max(y_hi, r);
  }
  const double span = std::max(y_hi - y_lo, 1e-3);
  y_lo = std::max(0.0, y_lo - 0.15 * span);
  y_hi += 0.1 * span;
  auto px = [&](double t_ms, double r) {
    return cv::Point(
        left + static_cast<int>((w - left - right) * t_ms / x_max),
        h - bottom - static_cast<int>((h - top - bottom) * (r - y_lo) / (y_hi - y_lo)));
  };
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200), blue(180, 90, 20), red(40, 40, 200);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and ticks.
  for (int i = 0; i <= 5; ++i) {
    const double t = x_max * i / 5, r = y_lo + (y_hi - y_lo) * i / 5;
    cv::line(img, px(t, y_lo), px(t, y_hi), grey, 1);
    cv::line(img, px(0, r), px(x_max, r), grey, 1);
    cv::putText(img, fmt(t, 1), px(t, y_lo) + cv::Point(-12, 20), font, 0.45, black, 1,
                cv::LINE_AA);
    cv::putText(img, fmt(r, 2), px(0, r) + cv::Point(-55, 5), font, 0.45, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, px(0, y_hi), px(x_max, y_lo), black, 1);
  cv::putText(img, "cumulative feature time per frame (ms)", cv::Point(w / 2 - 170, h - 20), font,
              0.55, black, 1, cv::LINE_AA);
  cv::putText(img, "held-out RMSE (m)", cv::Point(8, top - 15), font, 0.55, black, 1, cv::LINE_AA);
  cv::putText(img, title, cv::Point(left, 28), font, 0.6, black, 1, cv::LINE_AA);
  // The curve: constant prediction at 0 ms, then one point per prefix.
  std::vector<cv::Point> pts{px(0, constant_rmse)};
  for (std::size_t i = 0; i < steps.size(); ++i) pts.push_back(px(steps[i].cumulative_ms, rmse[i]));
  cv::polylines(img, pts, false, blue, 2, cv::LINE_AA);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    cv::circle(img, pts[i], 5, i == 0 ? grey : red, cv::FILLED, cv::LINE_AA);
    const std::string label = i == 0 ? "none" : "+" + steps[i - 1].name;
    const cv::Point off(8, i % 2 ? -12 : 22);
    cv::putText(img, label, pts[i] + off, font, 0.5, black, 1, cv::LINE_AA);
  }
  return img;
}

std::string mask_names(std::uint32_t mask, const std::vector<perception::GroupSlice>& groups) {
  std::string out;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (mask & (1u << g)) out += (out.empty() ? "" : ",") + groups[g].name;
  }
  return out;
}

}  // namespace

FeatureTimes time_feature_groups(const Settings& s, const std::string& data, int frames,
                                 int repeats, const fs::path& out, bool show_progress) {
  const DatasetManifest m = read_manifest(data);
  if (frames < 1) throw core::InputError("--frames must be >= 1");
  if (repeats < 1) throw core::InputError("--repeats must be >= 1");
  frames = std::min(frames, m.frames);
  const bool with_tree =
      std::any_of(m.groups.begin(), m.groups.end(),
                  [](const perception::GroupSlice& g) { return g.name == "tree"; });
  const auto tree = with_tree ? read_tree(data) : nullptr;
  std::vector<std::unique_ptr<perception::FeatureGroup>> groups;
  for (const auto& g : m.groups) {
    groups.push_back(perception::make_feature_group(g.name, s.features, tree));
    if (groups.back()->dims() != g.dims) {
      throw core::InputError(data + ": group " + g.name + " has " + std::to_string(g.dims) +
                             " features, the options give " +
                             std::to_string(groups.back()->dims()) +
                             " (was its configuration changed?)");
    }
  }
  const perception::PatchGrid grid(m.width_px, m.height_px, {m.patch_px});
  std::vector<std::vector<double>> ms(groups.size()), wall_ms(groups.size());
  {
    const core::OpenCvThreads single(1);
    core::Progress progress("timing feature groups", static_cast<std::size_t>(frames),
                            show_progress);
    cv::Mat out;
    for (int i = 0; i < frames; ++i) {
      const int f = static_cast<int>(static_cast<long>(i) * m.frames / frames);  // spread out
      const auto frame = perception::make_feature_frame(
          core::read_color_image(image_path(data, f, "_prev").string()),
          core::read_color_image(image_path(data, f, "").string()));
      if (i == 0) {
        for (const auto& g : groups) g->compute(frame, grid, out);  // warm caches, untimed
      }
      for (int r = 0; r < repeats; ++r) {
        for (std::size_t k = 0; k < groups.size(); ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          const double c0 = thread_cpu_ms();
          groups[k]->compute(frame, grid, out);
          ms[k].push_back(thread_cpu_ms() - c0);
          wall_ms[k].push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
        }
      }
      progress.advance();
    }
  }
  json j;
  j["kind"] = "thicket-feature-costs";
  j["format_version"] = kCostsVersion;
  j["data"] = data;
  j["frames"] = frames;
  j["repeats"] = repeats;
  j["threads"] = 1;
  j["clock"] = "thread CPU time (median_ms, min_ms, max_ms); wall time (wall_median_ms)";
  j["width_px"] = m.width_px;
  j["height_px"] = m.height_px;
  j["patch_px"] = m.patch_px;
  FeatureTimes times;
  times.frames = frames;
  times.repeats = repeats;
  double total = 0.0;
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const double med = core::median(ms[k]);
    const auto [lo, hi] = std::minmax_element(ms[k].begin(), ms[k].end());
    total += med;
    j["groups"].push_back({{"name", m.groups[k].name},
                           {"dims", m.groups[k].dims},
                           {"median_ms", med},
                           {"min_ms", *lo},
                           {"max_ms", *hi},
                           {"wall_median_ms", core::median(wall_ms[k])},
                           {"samples", ms[k].size()}});
    times.groups.push_back({m.groups[k].name, m.groups[k].dims, med, *lo, *hi,
                            core::median(wall_ms[k]), ms[k].size()});
  }
  times.total_ms = total;
  j["total_ms"] = total;
  core::StagedOutput staged(out.has_parent_path() ? out.parent_path() : fs::path("."));
  staged.write(out.filename().string(), j.dump(2) + "\n");
  staged.commit();
  return times;
}

FeatureSelection select_feature_groups(const Settings& s, const std::string& data,
                                       const std::string& method_text,
                                       const std::string& costs_path, const fs::path& out_dir,
                                       const std::function<void(const std::string&)>& log) {
  const auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  const auto method = perception::parse_selection_method(method_text);
  const DatasetManifest m = read_manifest(data);
  core::StagedFolder staged(out_dir, "sequence.json");  // refused before any work
  const fs::path costs_file =
      costs_path.empty() ? fs::path(data) / "costs.json" : fs::path(costs_path);
  const auto costs = read_costs(costs_file, data, m);
  std::vector<std::string> names;
  std::vector<double> cost_ms;
  for (const auto& g : costs) {
    names.push_back(g.name);
    cost_ms.push_back(g.median_ms);
  }
  const auto layout = layout_of(m, names);
  say("loading " + std::to_string(m.frames) + " frames of " + data);
  Split split;
  {
    const cv::Mat x = load_features(data, m, names);
    const cv::Mat y = load_labels(data, m, "labels.bin");
    split = split_rows(x, y, m.patches(), held_out_frames(m));
  }
  if (split.x_train.rows() == 0 || split.x_val.rows() == 0) {
    throw core::InputError(data + ": too few labelled patches to train and hold out");
  }
  const auto& opts = s.depth;
  const Eigen::VectorXf target = opts.target == perception::DepthTarget::kLog
                                     ? Eigen::VectorXf(split.y_train.array().log().matrix())
                                     : split.y_train;
  say("moments of " + std::to_string(split.x_train.rows()) + " patches x " +
      std::to_string(layout.dims()) + " features (target " + core::enum_name(opts.target) + ")");
  const perception::WhitenedGroups white(
      perception::group_moments(split.x_train, target, layout.groups));
  const auto steps = perception::greedy_sequence(white, cost_ms, method);
  const auto subsets = perception::all_subsets(white, cost_ms);
  const auto cmp = perception::compare_with_best(steps, subsets);

  std::shared_ptr<const perception::TreePixelClassifier> tree;
  if (std::find(names.begin(), names.end(), "tree") != names.end()) tree = read_tree(data);
  // No features: the training mean of the target, as the start of the curve.
  const double mean_target = target.cast<double>().mean();
  const float constant = static_cast<float>(
      std::clamp(opts.target == perception::DepthTarget::kLog ? std::exp(mean_target) : mean_target,
                 opts.min_depth_m, opts.max_depth_m));
  const double constant_rmse =
      perception::depth_metrics(Eigen::VectorXf::Constant(split.y_val.size(), constant),
                                split.y_val)
          .rmse_m;
  std::vector<double> rmse;
  json seq;
  seq["kind"] = "thicket-feature-sequence";
  seq["format_version"] = kSequenceVersion;
  seq["method"] = to_string(method);
  seq["data"] = data;
  seq["costs"] = costs_file.string();
  seq["regressor"] = core::enum_name(opts.regressor.kind);
  seq["target"] = core::enum_name(opts.target);
  seq["train_patches"] = split.x_train.rows();
  seq["heldout_patches"] = split.x_val.rows();
  seq["constant_heldout_rmse_m"] = constant_rmse;
  std::vector<perception::GroupSlice> prefix;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    prefix.push_back(layout.groups[static_cast<std::size_t>(steps[k].group)]);
    std::vector<std::string> prefix_names;
    for (const auto& g : prefix) prefix_names.push_back(g.name);
    say("prefix " + std::to_string(k + 1) + " (" + fmt(steps[k].cumulative_ms, 2) +
        " ms): fitting " + core::enum_name(opts.regressor.kind) + " on " + steps[k].name +
        (k ? " and the groups before it" : ""));
    const RowMatrixXf xt = columns(split.x_train, prefix), xv = columns(split.x_val, prefix);
    const bool needs_tree =
        std::find(prefix_names.begin(), prefix_names.end(), "tree") != prefix_names.end();
    const auto model =
        perception::DepthModel::train(layout_of(m, prefix_names), xt, split.y_train, xv,
                                      split.y_val, opts, needs_tree ? tree : nullptr);
    const std::string file = "prefix_" + std::to_string(k + 1) + ".yml";
    model.save(staged.stage(file).string());
    rmse.push_back(perception::depth_metrics(model.predict_rows(xv), split.y_val).rmse_m);
    seq["steps"].push_back({{"prefix", k + 1},
                            {"group", steps[k].name},
                            {"cost_ms", steps[k].cost_ms},
                            {"cumulative_ms", steps[k].cumulative_ms},
                            {"criterion", steps[k].criterion},
                            {"explained_variance", steps[k].explained_variance},
                            {"heldout_rmse_m", rmse.back()},
                            {"groups", prefix_names},
                            {"model", file}});
    say("  explained variance " + fmt(steps[k].explained_variance) + ", held-out rmse " +
        fmt(rmse.back()) + " m");
  }
  json opt;
  opt["kind"] = "thicket-feature-optimality";
  opt["method"] = to_string(method);
  opt["note"] =
      "explained variance (share of the target's variance, training patches) of the greedy "
      "prefix within each budget against the best of all subsets within it";
  double min_ratio = 1.0;
  for (const auto& b : cmp) {
    min_ratio = std::min(min_ratio, b.ratio);
    opt["budgets"].push_back({{"budget_ms", b.budget_ms},
                              {"greedy_prefix", b.greedy_prefix},
                              {"greedy_explained_variance", b.greedy_explained_variance},
                              {"best_groups", mask_names(b.best_mask, layout.groups)},
                              {"best_cost_ms", b.best_cost_ms},
                              {"best_explained_variance", b.best_explained_variance},
                              {"ratio", b.ratio}});
  }
  opt["min_ratio"] = min_ratio;
  for (const auto& sub : subsets) {
    opt["subsets"].push_back({{"groups", mask_names(sub.mask, layout.groups)},
                              {"cost_ms", sub.cost_ms},
                              {"explained_variance", sub.explained_variance}});
  }
  seq["min_optimality_ratio"] = min_ratio;
  staged.write("sequence.json", seq.dump(2) + "\n");
  staged.write("optimality.json", opt.dump(2) + "\n");
  const std::string title =
      (method == perception::SelectionMethod::kForwardRegression ? std::string("FR")
                                                                 : std::string("OMP")) +
      " feature sequence (" + core::enum_name(opts.regressor.kind) + ", " +
      std::to_string(split.x_val.rows()) + " held-out patches)";
  core::write_image(staged.stage("sequence.png").string(),
                    plot_sequence(title, constant_rmse, steps, rmse));
  staged.commit();
  FeatureSelection result;
  result.constant_heldout_rmse_m = constant_rmse;
  result.steps = steps;
  result.heldout_rmse_m = rmse;
  result.budgets = cmp.size();
  result.min_optimality_ratio = min_ratio;
  return result;
}

}  // namespace thicket::experiment
