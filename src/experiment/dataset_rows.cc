#include "thicket/experiment/dataset_rows.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/errors.h"
#include "thicket/core/matrix_io.h"

namespace thicket::experiment {
namespace fs = std::filesystem;
using perception::RowMatrixXf;

std::vector<DatasetGroup> dataset_groups(const fs::path& dir, const DatasetManifest& m,
                                         const std::vector<std::string>& names) {
  std::vector<DatasetGroup> out;
  for (const auto& name : names) {
    const bool held = std::any_of(m.groups.begin(), m.groups.end(),
                                  [&](const perception::GroupSlice& g) { return g.name == name; });
    if (!held) {
      throw core::InputError(dir.string() + ": the data set holds no '" + name + "' features");
    }
    out.push_back({name, feature_path(dir, name), {}});
  }
  return out;
}

namespace {

int dims_of(const DatasetManifest& m, const std::string& name) {
  for (const auto& g : m.groups) {
    if (g.name == name) return g.dims;
  }
  return -1;
}

}  // namespace

DatasetRows::DatasetRows(const DatasetManifest& m, std::vector<DatasetGroup> groups,
                         const cv::Mat& labels, const std::vector<bool>& frame_selected,
                         int block_frames)
    : groups_(std::move(groups)) {
  const int patches = m.patches();
  set_rows_ = static_cast<std::int64_t>(m.frames) * patches;
  block_rows_ = std::max(1, block_frames) * patches;
  if (groups_.empty()) throw core::InputError("data set rows: no feature group");
  if (static_cast<std::int64_t>(labels.total()) != set_rows_ || labels.type() != CV_32FC1 ||
      !labels.isContinuous()) {
    throw core::InputError("data set rows: " + std::to_string(labels.total()) +
                           " labels for frames x patches " + std::to_string(set_rows_));
  }
  if (static_cast<int>(frame_selected.size()) != m.frames) {
    throw core::InputError("data set rows: a selection of " +
                           std::to_string(frame_selected.size()) + " frames for " +
                           std::to_string(m.frames));
  }
  for (auto& g : groups_) {
    if (!g.rows.empty() && !g.rows.isContinuous()) g.rows = g.rows.clone();
    const int dims = dims_of(m, g.name);
    std::int64_t rows = 0, cols = 0;
    std::string where;
    if (!g.rows.empty()) {
      if (g.rows.type() != CV_32FC1) {
        throw core::InputError("data set rows: group " + g.name + " in memory is not CV_32FC1");
      }
      rows = g.rows.rows;
      cols = g.rows.cols;
      where = "group " + g.name + " (in memory)";
    } else {
      const core::FloatMatrixReader reader(g.file.string());
      rows = reader.rows();
      cols = reader.cols();
      where = g.file.string();
    }
    if (rows != set_rows_ || (dims >= 0 && cols != dims)) {
      throw core::InputError(where + ": " + std::to_string(rows) + "x" + std::to_string(cols) +
                             ", the manifest says " + std::to_string(set_rows_) + "x" +
                             std::to_string(dims));
    }
    offsets_.push_back(static_cast<int>(cols_));
    cols_ += cols;
  }
  keep_.assign(static_cast<std::size_t>(set_rows_), false);
  const float* y = labels.ptr<float>();
  std::int64_t kept = 0;
  for (std::int64_t r = 0; r < set_rows_; ++r) {
    const bool k =
        frame_selected[static_cast<std::size_t>(r / patches)] && std::isfinite(y[r]) && y[r] > 0;
    keep_[static_cast<std::size_t>(r)] = k;
    kept += k;
  }
  targets_.resize(kept);
  Eigen::Index i = 0;
  for (std::int64_t r = 0; r < set_rows_; ++r) {
    if (keep_[static_cast<std::size_t>(r)]) targets_[i++] = y[r];
  }
}

void DatasetRows::for_each_block(const perception::RowBlockFunction& f) const {
  std::vector<core::FloatMatrixReader> readers;
  readers.reserve(groups_.size());
  for (const auto& g : groups_) {
    if (g.rows.empty()) readers.emplace_back(g.file.string());
  }
  RowMatrixXf block;
  std::vector<float> buffer;
  Eigen::Index first = 0;  // index of the block's first kept row
  for (std::int64_t r0 = 0; r0 < set_rows_; r0 += block_rows_) {
    const std::int64_t n = std::min<std::int64_t>(block_rows_, set_rows_ - r0);
    Eigen::Index k = 0;
    for (std::int64_t r = r0; r < r0 + n; ++r) k += keep_[static_cast<std::size_t>(r)];
    if (k == 0) continue;  // nothing to read
    block.resize(k, cols_);
    std::size_t reader = 0;
    for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
      const DatasetGroup& g = groups_[gi];
      const int offset = offsets_[gi];
      const int dims =
          static_cast<int>((gi + 1 < groups_.size() ? offsets_[gi + 1] : cols_) - offset);
      const float* src = nullptr;
      if (g.rows.empty()) {
        buffer.resize(static_cast<std::size_t>(n * dims));
        readers[reader++].read_rows(r0, n, buffer.data());
        src = buffer.data();
      } else {
        src = g.rows.ptr<float>(static_cast<int>(r0));
      }
      Eigen::Index out = 0;
      for (std::int64_t r = 0; r < n; ++r) {
        if (!keep_[static_cast<std::size_t>(r0 + r)]) continue;
        std::copy(src + r * dims, src + (r + 1) * dims, block.row(out).data() + offset);
        ++out;
      }
    }
    f(first, block);
    first += k;
  }
}

}  // namespace thicket::experiment
