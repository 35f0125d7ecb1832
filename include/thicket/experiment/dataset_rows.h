// The feature rows of a data set (thicket/experiment/dataset.h) streamed from its files, so
// that the depth predictor (Dey, Shankar, Zeng et al., sec. "Monocular Depth Prediction"; the
// paper trains on 14,500 frames and holds out 1,500) can be trained and scored on sets larger
// than memory: a pass reads every group's file (features/<group>.bin, one float matrix each)
// a block of frames at a time with ordinary buffered reads (not mapped, so the pages read do
// not count in the process's resident memory), puts the groups side by side and keeps the
// rows of the selected frames whose label is finite and positive (the rule of split_rows,
// training_split.h). Memory: one block of rows, a bit per patch of the set and the labels of
// the rows kept.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "thicket/experiment/dataset.h"
#include "thicket/perception/row_source.h"

namespace thicket::experiment {

// The columns of one feature group: its file in the set, or (when `rows` is not empty) rows
// in memory, frames * patches of them (the tree features recomputed with another classifier).
struct DatasetGroup {
  std::string name;
  std::filesystem::path file;
  cv::Mat rows;  // CV_32F
};

// The groups `names` of the set's files (features/<name>.bin), checked against the manifest:
// a group it does not hold, or a file of other rows or columns, is a core::InputError naming it.
std::vector<DatasetGroup> dataset_groups(const std::filesystem::path& dir, const DatasetManifest& m,
                                         const std::vector<std::string>& names);

class DatasetRows final : public perception::RowSource {
 public:
  static constexpr int kDefaultBlockFrames = 8;  // 2,400 rows of 300-patch frames per block

  // `labels`: one per patch of the set (load_labels); `frame_selected`: one per frame. Every
  // group's file is opened and checked here (core::InputError naming it).
  DatasetRows(const DatasetManifest& m, std::vector<DatasetGroup> groups, const cv::Mat& labels,
              const std::vector<bool>& frame_selected, int block_frames = kDefaultBlockFrames);

  Eigen::Index rows() const override { return targets_.size(); }
  Eigen::Index cols() const override { return cols_; }
  void for_each_block(const perception::RowBlockFunction& f) const override;

  // The label of every row kept, in order.
  const Eigen::VectorXf& targets() const { return targets_; }

 private:
  std::vector<DatasetGroup> groups_;
  std::vector<int> offsets_;  // first column of each group
  Eigen::Index cols_ = 0;
  std::int64_t set_rows_ = 0;  // frames * patches
  int block_rows_ = 0;         // set rows read per block
  std::vector<bool> keep_;     // per set row
  Eigen::VectorXf targets_;
};

}  // namespace thicket::experiment
