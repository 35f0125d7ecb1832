#include "thicket/experiment/training_split.h"

#include <algorithm>
#include <cmath>

namespace thicket::experiment {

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

}  // namespace thicket::experiment
