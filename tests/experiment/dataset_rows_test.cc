// The streamed rows of a data set (dataset_rows.h) against the in-memory path they replace
// (load_features + split_rows), and depth training from them against training in memory, on
// a small generated set.
#include "thicket/experiment/dataset_rows.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "thicket/core/errors.h"
#include "thicket/experiment/dataset_generation.h"
#include "thicket/experiment/depth_runs.h"
#include "thicket/experiment/settings.h"
#include "thicket/experiment/training_split.h"
#include "thicket/perception/depth_metrics.h"
#include "thicket/perception/feature_set.h"
#include "thicket/perception/tree_classifier.h"

namespace thicket::experiment {
namespace {

namespace fs = std::filesystem;
using perception::RowMatrixXf;

class DatasetRowsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() /
            ("thicket_dataset_rows_test_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(root_);
    fs::create_directories(root_);
    Settings s;
    s.dataset.frames_per_world = 6;  // 4 forests, 4 strata: one held-out frame in each
    data_ = generate_dataset(s, 24, "groundtruth", perception::feature_group_names(), 4,
                             root_ / "data");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path root_, data_;
};
fs::path DatasetRowsTest::root_, DatasetRowsTest::data_;

std::vector<bool> negated(const std::vector<bool>& v) {
  std::vector<bool> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = !v[i];
  return out;
}

TEST_F(DatasetRowsTest, HoldTheRowsOfSplitRowsWhateverTheBlocks) {
  const DatasetManifest m = read_manifest(data_);
  cv::Mat y = load_labels(data_, m, "labels.bin").clone();
  // Unusable labels (stereo leaves NaN where it finds no match) drop their rows: a few in
  // training frames, one in a held-out frame.
  const auto held = held_out_frames(m);
  int held_row = 0;
  while (!held[static_cast<std::size_t>(held_row / m.patches())]) ++held_row;
  for (const int r : {0, 7, 301, 2999, held_row + 5}) y.at<float>(r) = std::nanf("");
  y.at<float>(1234) = 0.0f;
  for (const std::vector<std::string>& names :
       {std::vector<std::string>{"flow", "radon", "structure_tensor", "laws", "hog", "tree"},
        std::vector<std::string>{"hog", "flow"}}) {
    const Split ref = split_rows(load_features(data_, m, names), y, m.patches(), held);
    ASSERT_GT(ref.x_val.rows(), 0);
    ASSERT_EQ(ref.x_train.rows() + ref.x_val.rows(), m.frames * m.patches() - 6);
    for (const int block_frames : {1, 5, 100}) {
      const auto groups = dataset_groups(data_, m, names);
      const DatasetRows train(m, groups, y, negated(held), block_frames);
      const DatasetRows val(m, groups, y, held, block_frames);
      EXPECT_EQ(train.cols(), ref.x_train.cols());
      EXPECT_EQ(perception::collect_rows(train), ref.x_train) << block_frames;
      EXPECT_EQ(perception::collect_rows(val), ref.x_val) << block_frames;
      EXPECT_EQ(train.targets(), ref.y_train);
      EXPECT_EQ(val.targets(), ref.y_val);
    }
  }
}

TEST_F(DatasetRowsTest, StreamedTrainingAndEvaluationEqualTheInMemoryModel) {
  const Settings s;
  const fs::path model_path = root_ / "model.yml";
  const DepthTraining streamed = train_depth_model(s, data_.string(), "cls", "all", model_path);
  const perception::DepthModel model = perception::DepthModel::load(model_path.string());

  const DatasetManifest m = read_manifest(data_);
  const auto names = perception::parse_feature_groups("all");
  const Split split =
      split_rows(load_features(data_, m, names), load_labels(data_, m, "labels.bin"), m.patches(),
                 held_out_frames(m));
  auto tree = std::make_shared<const perception::TreePixelClassifier>(
      perception::TreePixelClassifier::read_file((data_ / "tree_classifier.yml").string(),
                                                 "tree_classifier"));
  perception::FitReport report;
  const auto in_memory =
      perception::DepthModel::train(layout_of(m, names), split.x_train, split.y_train, split.x_val,
                                    split.y_val, s.depth, tree, &report);
  ASSERT_EQ(streamed.report.iterations.size(), report.iterations.size());
  EXPECT_EQ(streamed.report.kept_iterations, report.kept_iterations);
  EXPECT_EQ(streamed.report.train_rows, split.x_train.rows());
  EXPECT_EQ(streamed.report.validation_rows, split.x_val.rows());
  for (std::size_t t = 0; t < report.iterations.size(); ++t) {
    EXPECT_NEAR(streamed.report.iterations[t].validation_rmse, report.iterations[t].validation_rmse,
                1e-5 * report.iterations[t].validation_rmse)
        << t;
  }
  const Eigen::VectorXf a = model.predict_rows(split.x_val),
                        b = in_memory.predict_rows(split.x_val);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-3);
  const auto held = perception::depth_metrics(b, split.y_val);
  EXPECT_NEAR(streamed.heldout.rmse_m, held.rmse_m, 1e-4);
  EXPECT_EQ(streamed.heldout.count, held.count);

  // depth eval streams too: its metrics are those of every labelled patch in memory.
  const DepthEvaluation eval =
      evaluate_depth_model(model_path.string(), data_.string(), root_ / "eval.json", false);
  const Split all =
      split_rows(load_features(data_, m, names), load_labels(data_, m, "labels_groundtruth.bin"),
                 m.patches(), std::vector<bool>(m.frames, false));
  const auto in = model.interpret_rows(all.x_train);
  perception::DepthMetricOptions mo;
  mo.max_depth_m = m.max_depth_m;
  ASSERT_EQ(eval.interpretations.size(), 3u);
  EXPECT_NEAR(eval.interpretations[0].second.rmse_m,
              perception::depth_metrics(in.nominal, all.y_train, mo).rmse_m, 1e-6);
  EXPECT_NEAR(eval.interpretations[1].second.rmse_m,
              perception::depth_metrics(in.near, all.y_train, mo).rmse_m, 1e-6);
  EXPECT_EQ(eval.interpretations[0].second.count, all.x_train.rows());
}

TEST_F(DatasetRowsTest, AFeatureFileCutShortIsAnErrorNamingIt) {
  const fs::path copy = root_ / "short";
  fs::copy(data_, copy, fs::copy_options::recursive);
  const DatasetManifest m = read_manifest(copy);
  const cv::Mat y = load_labels(copy, m, "labels.bin");
  const fs::path hog = feature_path(copy, "hog");
  const auto groups = dataset_groups(copy, m, {"flow", "hog"});
  const DatasetRows before(m, groups, y, std::vector<bool>(m.frames, true), 2);
  fs::resize_file(hog, fs::file_size(hog) - 4096);
  try {
    DatasetRows(m, groups, y, std::vector<bool>(m.frames, true));
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(hog.string()), std::string::npos) << e.what();
  }
  // Cut short under a source already open: the pass that reaches the end fails.
  EXPECT_THROW(before.for_each_block([](Eigen::Index, perception::FeatureRows) {}),
               core::InputError);
  EXPECT_THROW(dataset_groups(copy, m, {"flow", "colour"}), core::InputError);
}

}  // namespace
}  // namespace thicket::experiment
