#include "thicket/experiment/training_split.h"

#include <algorithm>
#include <cmath>
#include <map>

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
  std::vector<bool> held_out(static_cast<std::size_t>(m.frames), false);
  // Frames of each forest, in order; forests of each stratum, in order.
  std::map<int, std::vector<int>> frames_of;
  for (int f = 0; f < m.frames; ++f) frames_of[m.frame_info[f].world].push_back(f);
  std::map<std::pair<double, std::string>, std::vector<int>> strata;
  for (const auto& [world, frames] : frames_of) {
    const DatasetFrame& info = m.frame_info[frames.front()];
    strata[{info.density_per_m2, info.illumination}].push_back(world);
  }
  for (const auto& [stratum, worlds] : strata) {
    const int n = static_cast<int>(worlds.size());
    if (n >= 2) {
      const int val = std::max(1, n / 10);
      for (int i = n - val; i < n; ++i) {
        for (int f : frames_of[worlds[i]]) held_out[static_cast<std::size_t>(f)] = true;
      }
    } else {
      const auto& frames = frames_of[worlds.front()];
      const int k = static_cast<int>(frames.size());
      for (int i = k - std::max(1, k / 10); i < k; ++i) {
        held_out[static_cast<std::size_t>(frames[i])] = true;
      }
    }
  }
  return held_out;
}

}  // namespace thicket::experiment
