// thicket depth train | eval | predict: the monocular depth predictor on data sets from
// `thicket dataset generate` (apps/dataset.h) and on image pairs.
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "commands.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/core/progress.h"
#include "thicket/experiment/depth_runs.h"
#include "thicket/experiment/selection_folder.h"
#include "thicket/perception/depth_metrics.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/tree_features.h"

namespace thicket::app {
namespace fs = std::filesystem;

void cmd_depth_train(const Settings& s, const Common& c, const std::string& data,
                     const std::string& regressor, const std::string& groups) {
  const fs::path out = c.out.empty() ? fs::path("model.yml") : fs::path(c.out);
  refuse_output_over_inputs(out.string(), {{"--data", data}});
  const auto r = experiment::train_depth_model(s, data, regressor, groups, out,
                                               [&](const std::string& l) { say(c, l); });
  say(c, "kept " + std::to_string(r.report.kept_iterations) + " iteration(s) (" +
             r.report.stop_reason + "); held-out rmse " + fmt(r.heldout.rmse_m) + " m, abs rel " +
             fmt(r.heldout.abs_rel) + "; fit " + fmt(r.report.total_s, 1) + " s");
  say(c, "wrote " + out.string());
}

void cmd_depth_eval(const Settings& s, const Common& c, const std::string& model,
                    const std::string& data) {
  (void)s;
  const fs::path out = c.out.empty() ? fs::path("metrics.json") : fs::path(c.out);
  refuse_output_over_inputs(out.string(), {{"--model", model}, {"--data", data}});
  const auto r = experiment::evaluate_depth_model(model, data, out, !c.quiet);
  for (const auto& [name, d] : r.interpretations) {
    say(c, name + ": rmse " + fmt(d.rmse_m) + " m, abs rel " + fmt(d.abs_rel) + ", log10 " +
               fmt(d.log10) + ", delta<1.25 " + fmt(d.delta_1_25) + ", near-miss rate " +
               fmt(d.near_miss_rate));
  }
  say(c, "wrote " + out.string());
}

void cmd_depth_predict(const Settings& s, const Common& c, const std::string& model_arg,
                       const std::string& prev_path, const std::string& image_path_arg,
                       double budget_ms) {
  if (budget_ms < 0) budget_ms = s.depth.budget_ms;  // not given: perception.depth.budget_ms
  refuse_output_over_inputs(
      c.out.empty() ? "depth" : c.out,
      {{"--model", model_arg}, {"--prev", prev_path}, {"--image", image_path_arg}});
  std::string model_path = model_arg;
  if (fs::is_directory(model_arg)) {
    // A selection folder (features select): the longest prefix within the budget.
    const experiment::PrefixChoice choice = experiment::choose_prefix(model_arg, budget_ms);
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
  core::StagedFolder out(c.out.empty() ? fs::path("depth") : fs::path(c.out), "nominal.pfm");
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
  say(c, "wrote " + out.target().string() + "/{nominal,near,far}.{pfm,png}, overlay.png");
}

}  // namespace thicket::app
