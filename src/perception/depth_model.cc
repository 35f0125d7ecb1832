#include "thicket/perception/depth_model.h"

#include <algorithm>
#include <cmath>

#include "file_storage_internal.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {

const core::EnumNames<DepthTarget>& enum_names(DepthTarget) {
  static const core::EnumNames<DepthTarget> names{{"log", DepthTarget::kLog},
                                                  {"metres", DepthTarget::kMetres}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, DepthModelOptions& o) {
  s.add_enum(p + ".target", &o.target, "what the regressor fits");
  s.add(p + ".min_depth_m", &o.min_depth_m, "m", "predictions are clamped to at least this")
      .min(0, true);
  s.add(p + ".max_depth_m", &o.max_depth_m, "m", "predictions are clamped to at most this").min(1);
  s.check(p + ".max_depth_m", "> min_depth_m", [&o] { return o.max_depth_m > o.min_depth_m; });
  s.add(p + ".budget_ms", &o.budget_ms, "ms",
        "feature time per frame: the longest prefix of a feature selection within it is "
        "computed (0: every group)")
      .min(0);
  describe(s, p + ".regressor", o.regressor);
  describe(s, p + ".lut", o.lut);
}

std::vector<std::string> FeatureLayout::names() const {
  std::vector<std::string> out;
  for (const auto& g : groups) out.push_back(g.name);
  return out;
}

namespace {

Eigen::VectorXf to_target(TargetVector depth_m, DepthTarget target) {
  if (target == DepthTarget::kLog) return depth_m.array().log().matrix();
  return depth_m;
}

void check_depths(TargetVector d, const char* what) {
  if (!(d.array() > 0.0f).all() || !d.allFinite()) {
    throw core::InputError(std::string("depth model: ") + what +
                           " depths must be finite and positive");
  }
}

}  // namespace

DepthModel DepthModel::train(const FeatureLayout& layout, FeatureRows x_train,
                             TargetVector depth_train_m, FeatureRows x_val,
                             TargetVector depth_val_m, const DepthModelOptions& opts,
                             std::shared_ptr<const TreePixelClassifier> tree_classifier,
                             FitReport* report, const IterationCallback& on_iteration) {
  return train(layout, MatrixRows(x_train), depth_train_m, MatrixRows(x_val), depth_val_m, opts,
               std::move(tree_classifier), report, on_iteration);
}

DepthModel DepthModel::train(const FeatureLayout& layout, const RowSource& x_train,
                             TargetVector depth_train_m, const RowSource& x_val,
                             TargetVector depth_val_m, const DepthModelOptions& opts,
                             std::shared_ptr<const TreePixelClassifier> tree_classifier,
                             FitReport* report, const IterationCallback& on_iteration) {
  core::validate(opts, "perception.depth");
  if (x_train.cols() != layout.dims()) {
    throw core::InputError("depth model: " + std::to_string(x_train.cols()) +
                           " feature columns, the layout has " + std::to_string(layout.dims()));
  }
  if (x_val.rows() == 0) throw core::InputError("depth model: no held-out rows for the LUT");
  check_depths(depth_train_m, "training");
  check_depths(depth_val_m, "held-out");
  DepthModel m;
  m.layout_ = layout;
  m.target_ = opts.target;
  m.min_depth_m_ = opts.min_depth_m;
  m.max_depth_m_ = opts.max_depth_m;
  m.tree_ = std::move(tree_classifier);
  m.regressor_ = make_regressor(opts.regressor);
  const FitReport r = m.regressor_->fit(x_train, to_target(depth_train_m, opts.target), x_val,
                                        to_target(depth_val_m, opts.target), on_iteration);
  if (report) *report = r;
  auto lut_opts = opts.lut;
  lut_opts.max_depth_m = static_cast<int>(std::ceil(opts.max_depth_m));
  m.lut_ = ErrorLut::build(m.predict_rows(x_val), depth_val_m, lut_opts);
  return m;
}

namespace {

Eigen::VectorXf clamp_depth(Eigen::VectorXf y, DepthTarget target, double lo_m, double hi_m) {
  if (target == DepthTarget::kLog) y = y.array().exp().matrix();
  return y.array().max(static_cast<float>(lo_m)).min(static_cast<float>(hi_m)).matrix();
}

}  // namespace

Eigen::VectorXf DepthModel::predict_rows(FeatureRows x) const {
  return clamp_depth(regressor_->predict(x), target_, min_depth_m_, max_depth_m_);
}

Eigen::VectorXf DepthModel::predict_rows(const RowSource& x) const {
  return clamp_depth(regressor_->predict(x), target_, min_depth_m_, max_depth_m_);
}

Interpretations DepthModel::interpret_rows(FeatureRows x) const {
  return lut_.interpret(predict_rows(x));
}

Interpretations DepthModel::interpret_rows(const RowSource& x) const {
  return lut_.interpret(predict_rows(x));
}

void DepthModel::save(const std::string& path) const {
  save_file_storage(path, [&](cv::FileStorage& fs) {
    fs << "kind"
       << "thicket-depth-model";
    fs << "format_version" << kFormatVersion;
    fs << "width_px" << layout_.width_px << "height_px" << layout_.height_px;
    fs << "patch_px" << layout_.patch_px;
    fs << "groups"
       << "[";
    for (const auto& g : layout_.groups) {
      fs << "{"
         << "name" << g.name << "offset" << g.offset << "dims" << g.dims << "}";
    }
    fs << "]";
    fs << "target" << core::enum_name(target_) << "min_depth_m" << min_depth_m_ << "max_depth_m"
       << max_depth_m_;
    fs << "camera_profile" << camera_profile_;
    regressor_->write(fs, "regressor");
    lut_.write(fs, "lut");
    if (tree_) tree_->write(fs, "tree_classifier");
  });
}

namespace {

cv::FileNode need(const cv::FileNode& parent, const std::string& key, const std::string& path) {
  cv::FileNode n = parent[key];
  if (n.empty()) throw core::InputError(path + ": model has no key '" + key + "'");
  return n;
}

}  // namespace

DepthModel DepthModel::load(const std::string& path) {
  const cv::FileStorage fs = open_file_storage(path, "model file");
  const cv::FileNode root = fs.root();
  if (!root.isMap()) throw core::InputError(path + ": not a thicket depth model (not a mapping)");
  if (static_cast<std::string>(need(root, "kind", path)) != "thicket-depth-model") {
    throw core::InputError(path + ": not a thicket depth model (kind)");
  }
  const int version = static_cast<int>(need(root, "format_version", path));
  if (version != kFormatVersion) {
    throw core::InputError(path + ": model format version " + std::to_string(version) +
                           ", this thicket reads version " + std::to_string(kFormatVersion));
  }
  DepthModel m;
  try {
    m.layout_.width_px = static_cast<int>(need(root, "width_px", path));
    m.layout_.height_px = static_cast<int>(need(root, "height_px", path));
    m.layout_.patch_px = static_cast<int>(need(root, "patch_px", path));
    int offset = 0;
    for (const auto& g : need(root, "groups", path)) {
      GroupSlice s{static_cast<std::string>(g["name"]), static_cast<int>(g["offset"]),
                   static_cast<int>(g["dims"])};
      const auto& known = feature_group_names();
      if (std::find(known.begin(), known.end(), s.name) == known.end()) {
        throw core::InputError(path + ": groups: '" + s.name +
                               "' is not a feature group (flow, radon, structure_tensor, laws, "
                               "hog, tree)");
      }
      if (s.offset != offset || s.dims <= 0) {
        throw core::InputError(path + ": groups: inconsistent offset or dims of " + s.name);
      }
      offset += s.dims;
      m.layout_.groups.push_back(s);
    }
    m.target_ = core::enum_from_name<DepthTarget>(
        static_cast<std::string>(need(root, "target", path)), path + ": target");
    m.min_depth_m_ = static_cast<double>(need(root, "min_depth_m", path));
    m.max_depth_m_ = static_cast<double>(need(root, "max_depth_m", path));
    if (!root["camera_profile"].empty()) {
      m.camera_profile_ = static_cast<std::string>(root["camera_profile"]);
    }
    m.regressor_ = read_regressor(need(root, "regressor", path));
    m.lut_ = ErrorLut::read(need(root, "lut", path));
    if (!root["tree_classifier"].empty()) {
      m.tree_ = std::make_shared<const TreePixelClassifier>(
          TreePixelClassifier::read(root["tree_classifier"]));
    }
  } catch (const core::InputError& e) {
    const std::string what = e.what();
    throw core::InputError(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  } catch (const cv::Exception& e) {
    throw core::InputError(path + ": malformed model (" + e.msg + ")");
  }
  if (m.layout_.groups.empty()) throw core::InputError(path + ": groups: empty");
  if (!(m.min_depth_m_ > 0 && m.max_depth_m_ > m.min_depth_m_ && m.max_depth_m_ < 1e6)) {
    throw core::InputError(path + ": min_depth_m " + std::to_string(m.min_depth_m_) +
                           " and max_depth_m " + std::to_string(m.max_depth_m_) +
                           ": expected 0 < min_depth_m < max_depth_m < 1e6");
  }
  const auto& l = m.layout_;
  if (!(l.patch_px > 0 && l.width_px > 0 && l.height_px > 0 && l.width_px % l.patch_px == 0 &&
        l.height_px % l.patch_px == 0)) {
    throw core::InputError(path + ": width_px " + std::to_string(l.width_px) + " and height_px " +
                           std::to_string(l.height_px) + ": expected multiples of patch_px " +
                           std::to_string(l.patch_px));
  }
  if (m.regressor_->feature_count() != m.layout_.dims()) {
    throw core::InputError(path + ": regressor has " +
                           std::to_string(m.regressor_->feature_count()) +
                           " features, the groups " + std::to_string(m.layout_.dims()));
  }
  const auto names = m.layout_.names();
  if (std::find(names.begin(), names.end(), "tree") != names.end() && !m.tree_) {
    throw core::InputError(path + ": uses the tree group but holds no tree_classifier");
  }
  // Numbers that overflow (a standardizer's mean of 1e308, say) make every depth NaN, and the
  // flight would go blind without a word: the prediction of all-zero features must be finite.
  const RowMatrixXf zeros = RowMatrixXf::Zero(1, m.layout_.dims());
  if (!m.regressor_->predict(zeros).allFinite()) {
    throw core::InputError(path +
                           ": regressor: the prediction of zero features is not finite "
                           "(its numbers overflow; retrain the model)");
  }
  return m;
}

DepthPredictor::DepthPredictor(DepthModel model, const FeatureOptions& opts)
    : model_(std::move(model)),
      grid_(model_.layout().width_px, model_.layout().height_px, {model_.layout().patch_px}),
      extractor_(model_.layout().names(), opts, model_.tree_classifier()),
      needs_pairs_(extractor_.uses_previous_frame()) {
  for (std::size_t i = 0; i < extractor_.layout().size(); ++i) {
    const auto& want = model_.layout().groups[i];
    const auto& got = extractor_.layout()[i];
    if (want.dims != got.dims) {
      throw core::InputError("depth model: group " + want.name + " was trained with " +
                             std::to_string(want.dims) + " features, the options give " +
                             std::to_string(got.dims) + " (was its configuration changed?)");
    }
  }
}

cv::Mat DepthPredictor::features(const FeatureFrame& frame, std::vector<double>* group_ms) const {
  if (frame.bgr.cols != grid_.width_px() || frame.bgr.rows != grid_.height_px()) {
    throw core::InputError("depth model: trained on " + std::to_string(grid_.width_px()) + "x" +
                           std::to_string(grid_.height_px()) + " images, got " +
                           std::to_string(frame.bgr.cols) + "x" + std::to_string(frame.bgr.rows));
  }
  return extractor_.compute(frame, grid_, group_ms);
}

DepthMaps DepthPredictor::predict(const cv::Mat& prev_bgr, const cv::Mat& bgr,
                                  std::vector<double>* group_ms) const {
  const bool pair = needs_frame_pairs() || !prev_bgr.empty();
  const cv::Mat f =
      features(pair ? make_feature_frame(prev_bgr, bgr) : make_feature_frame(bgr), group_ms);
  const Eigen::Map<const RowMatrixXf> rows(f.ptr<float>(), f.rows, f.cols);
  const Interpretations in = model_.interpret_rows(rows);
  DepthMaps maps;
  auto to_map = [&](const Eigen::VectorXf& v) {
    cv::Mat m(grid_.rows(), grid_.cols(), CV_32F);
    std::copy(v.data(), v.data() + v.size(), m.ptr<float>());
    return m;
  };
  maps.nominal = to_map(in.nominal);
  maps.near = to_map(in.near);
  maps.far = to_map(in.far);
  return maps;
}

}  // namespace thicket::perception
