#include "thicket/perception/stereo.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

int sgbm_mode(SgmMode mode) {
  switch (mode) {
    case SgmMode::kSgbm:
      return cv::StereoSGBM::MODE_SGBM;
    case SgmMode::kHh:
      return cv::StereoSGBM::MODE_HH;
    case SgmMode::k3Way:
      return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SgmMode::kHh4:
      return cv::StereoSGBM::MODE_HH4;
  }
  return cv::StereoSGBM::MODE_SGBM_3WAY;  // unreachable: options are validated first
}

}  // namespace

const core::EnumNames<SgmMode>& enum_names(SgmMode) {
  static const core::EnumNames<SgmMode> names{{"sgbm", SgmMode::kSgbm},
                                              {"hh", SgmMode::kHh},
                                              {"3way", SgmMode::k3Way},
                                              {"hh4", SgmMode::kHh4}};
  return names;
}

void describe(core::ConfigSchema& s, const std::string& p, StereoOptions& o) {
  s.add(p + ".num_disparities", &o.num_disparities, "px",
        "disparity search range, a multiple of 16 (0: the calibration's ndisp rounded up)")
      .min(0)
      .max(kMaxDisparities);
  s.check(p + ".num_disparities", "a multiple of 16", [&o] { return o.num_disparities % 16 == 0; });
  s.add(p + ".min_disparity_px", &o.min_disparity_px, "px", "smallest disparity searched")
      .min(-1024)
      .max(1024);
  s.add(p + ".block_size_px", &o.block_size_px, "px", "side of the matched block (odd)")
      .min(1)
      .max(11);
  s.check(p + ".block_size_px", "odd", [&o] { return o.block_size_px % 2 == 1; });
  s.add(p + ".p1", &o.p1, "", "SGM penalty of a 1 px disparity step, per channel and block pixel")
      .min(0)
      .max(1000);
  s.add(p + ".p2", &o.p2, "",
        "SGM penalty of a larger disparity step, per channel and block pixel (> p1)")
      .min(0, true)
      .max(4000);
  s.check(p + ".p2", "> p1", [&o] { return o.p2 > o.p1; });
  s.add(p + ".uniqueness_pct", &o.uniqueness_pct, "%",
        "margin by which the best cost must beat the second best")
      .min(0)
      .max(100);
  s.add(p + ".speckle_window_px", &o.speckle_window_px, "px",
        "blobs of at most this area are removed as speckles (0: off)")
      .min(0);
  s.add(p + ".speckle_range", &o.speckle_range, "px",
        "largest disparity step inside one speckle blob")
      .min(0)
      .max(64);
  s.add(p + ".disp12_max_diff", &o.disp12_max_diff, "px",
        "left-right check: largest left/right disparity difference (OpenCV raises 0 to 1)")
      .min(0);
  s.add(p + ".pre_filter_cap", &o.pre_filter_cap, "",
        "clip of the x-derivative prefilter (OpenCV raises lower values to 15)")
      .min(1)
      .max(63);
  s.add_enum(p + ".mode", &o.mode,
             "SGM variant: sgbm (5 paths), hh (8 paths, full image), 3way, hh4");
  s.add(p + ".grey", &o.grey, "", "match grey images instead of colour");
  s.add(p + ".reject_range_ends", &o.reject_range_ends, "",
        "a best match at either end of the search range is unknown");
  s.add(p + ".pad_left", &o.pad_left, "",
        "pad the images on the left so that the leftmost columns get disparities");
}

cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const StereoOptions& o) {
  if (left.empty() || right.empty()) throw core::InputError("stereo: an image is empty");
  if (left.size() != right.size() || left.type() != right.type()) {
    throw core::InputError("stereo: the left and right images differ in size or type");
  }
  if (left.type() != CV_8UC1 && left.type() != CV_8UC3) {
    throw core::InputError("stereo: images must be 8-bit grey or BGR");
  }
  core::validate(o, "perception.stereo");
  const int ndisp = o.num_disparities > 0 ? o.num_disparities : 64;
  cv::Mat l = left, r = right;
  if (o.grey && left.channels() == 3) {
    cv::cvtColor(left, l, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, r, cv::COLOR_BGR2GRAY);
  }
  const double area = static_cast<double>(l.channels()) * o.block_size_px * o.block_size_px;
  const int p1 = static_cast<int>(std::lround(o.p1 * area));
  const int p2 = std::max(p1 + 1, static_cast<int>(std::lround(o.p2 * area)));
  auto sgbm = cv::StereoSGBM::create(o.min_disparity_px, ndisp, o.block_size_px, p1, p2,
                                     o.disp12_max_diff, o.pre_filter_cap, o.uniqueness_pct,
                                     o.speckle_window_px, o.speckle_range, sgbm_mode(o.mode));
  cv::Mat fixed;  // CV_16S, 1/16 px; (min_disparity - 1) * 16 where unknown
  const int pad = o.pad_left ? ndisp + std::max(0, o.min_disparity_px) : 0;
  // The columns OpenCV matches: where every disparity searched stays inside the image.
  const int matched =
      l.cols + pad + std::min(0, o.min_disparity_px) - std::max(0, o.min_disparity_px + ndisp);
  if (matched < 1) {
    throw core::InputError(
        "perception.stereo.min_disparity_px = " + std::to_string(o.min_disparity_px) +
        " and num_disparities " + std::to_string(ndisp) + ": the search leaves no column of the " +
        std::to_string(l.cols) + " px wide images to match");
  }
  if (o.pad_left) {
    cv::Mat lp, rp, fp;
    cv::copyMakeBorder(l, lp, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(r, rp, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    sgbm->compute(lp, rp, fp);
    fixed = fp.colRange(pad, fp.cols);
  } else {
    sgbm->compute(l, r, fixed);
  }
  cv::Mat disp(fixed.size(), CV_32FC1);
  // SGBM leaves no sub-pixel fraction at the range ends, so these are exact multiples of 16.
  const int lowest = o.min_disparity_px * 16, highest = (o.min_disparity_px + ndisp - 1) * 16;
  for (int y = 0; y < fixed.rows; ++y) {
    const short* in = fixed.ptr<short>(y);
    float* out = disp.ptr<float>(y);
    for (int x = 0; x < fixed.cols; ++x) {
      const bool unknown =
          in[x] < lowest || (o.reject_range_ends && (in[x] == lowest || in[x] == highest));
      out[x] = unknown ? kInf : static_cast<float>(in[x]) / 16.0f;
    }
  }
  return disp;
}

MiddleburyCalib read_middlebury_calib(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path + ": cannot open the calibration");
  std::map<std::string, std::pair<std::string, int>> values;  // key -> (value, line)
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw core::InputError(path + ":" + std::to_string(n) + ": expected key=value, got '" + line +
                             "'");
    }
    std::string key = line.substr(0, eq);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    if (const auto it = values.find(key); it != values.end()) {
      throw core::InputError(path + ":" + std::to_string(n) + ": duplicate key " + key +
                             " (also on line " + std::to_string(it->second.second) + ")");
    }
    values[key] = {line.substr(eq + 1), n};
  }
  auto where = [&](const std::string& key) {
    return path + ":" + std::to_string(values.at(key).second) + ": " + key;
  };
  auto require = [&](const std::string& key) -> const std::string& {
    const auto it = values.find(key);
    if (it == values.end()) throw core::InputError(path + ": missing key " + key);
    return it->second.first;
  };
  // A number, optionally followed by a unit suffix that is returned in `suffix`.
  auto number = [&](const std::string& key, std::string* suffix) {
    const std::string& text = require(key);
    std::istringstream ss(text);
    double v = 0;
    std::string rest;
    if (!(ss >> v)) throw core::InputError(where(key) + ": expected a number, got '" + text + "'");
    ss >> rest;
    std::string more;
    if (ss >> more || (!suffix && !rest.empty()) || !std::isfinite(v)) {
      throw core::InputError(where(key) + ": expected a number, got '" + text + "'");
    }
    if (suffix) *suffix = rest;
    return v;
  };
  auto integer = [&](const std::string& key) {
    const double v = number(key, nullptr);
    if (v != std::floor(v) || v < 0 || v > 1e6) {
      throw core::InputError(where(key) + ": expected a non-negative integer");
    }
    return static_cast<int>(v);
  };

  MiddleburyCalib c;
  {
    std::string text = require("cam0");
    const auto open = text.find('['), close = text.find(']');
    if (open == std::string::npos || close == std::string::npos || close < open) {
      throw core::InputError(where("cam0") + ": expected [f 0 cx; 0 f cy; 0 0 1], got '" + text +
                             "'");
    }
    std::string inner = text.substr(open + 1, close - open - 1);
    for (char& ch : inner) {
      if (ch == ';' || ch == ',') ch = ' ';
    }
    std::istringstream ss(inner);
    std::vector<double> m;
    for (double v; ss >> v;) m.push_back(v);
    if (!ss.eof() || m.size() != 9) {
      throw core::InputError(where("cam0") + ": expected 9 numbers [f 0 cx; 0 f cy; 0 0 1], got '" +
                             text + "'");
    }
    if (!(m[0] > 0) || !(m[4] > 0)) {
      throw core::InputError(where("cam0") + ": focal length must be positive");
    }
    c.f_px = m[0];
    c.cx_px = m[2];
    c.cy_px = m[5];
  }
  c.doffs_px = number("doffs", nullptr);
  std::string unit;
  const double baseline = number("baseline", &unit);
  if (unit.empty() || unit == "mm") {
    c.baseline_m = baseline / 1000.0;  // the Middlebury convention
  } else if (unit == "m") {
    c.baseline_m = baseline;
  } else {
    throw core::InputError(where("baseline") + ": unit '" + unit + "': expected mm or m");
  }
  if (!(c.baseline_m > 0)) throw core::InputError(where("baseline") + ": must be positive");
  c.width_px = integer("width");
  c.height_px = integer("height");
  if (c.width_px == 0 || c.height_px == 0) {
    throw core::InputError(where(c.width_px == 0 ? "width" : "height") + ": must be positive");
  }
  if (values.count("ndisp")) c.ndisp = integer("ndisp");
  if (c.ndisp > kMaxDisparities) {
    throw core::InputError(where("ndisp") + " = " + std::to_string(c.ndisp) + ": must be in [0, " +
                           std::to_string(kMaxDisparities) +
                           "] (perception.stereo.num_disparities has the same limit)");
  }
  return c;
}

int disparity_range(const StereoOptions& opts, const MiddleburyCalib* calib) {
  if (opts.num_disparities > 0) return opts.num_disparities;
  if (calib && calib->ndisp > 0) return (calib->ndisp + 15) / 16 * 16;
  return 64;
}

cv::Mat disparity_to_depth(const cv::Mat& disparity_px, double f_px, double baseline_m,
                           double doffs_px, NoMatch no_match) {
  if (disparity_px.type() != CV_32FC1) {
    throw core::InputError("disparity_to_depth: disparity must be CV_32FC1");
  }
  cv::Mat depth(disparity_px.size(), CV_32FC1);
  const double fb = f_px * baseline_m;
  const float none = no_match == NoMatch::kNaN ? std::numeric_limits<float>::quiet_NaN() : kInf;
  for (int y = 0; y < disparity_px.rows; ++y) {
    const float* d = disparity_px.ptr<float>(y);
    float* z = depth.ptr<float>(y);
    for (int x = 0; x < disparity_px.cols; ++x) {
      const double sum = static_cast<double>(d[x]) + doffs_px;
      z[x] = std::isfinite(d[x]) && sum > 0 ? static_cast<float>(fb / sum) : none;
    }
  }
  return depth;
}

StereoMetrics evaluate_disparity(const cv::Mat& disparity_px, const cv::Mat& gt_px,
                                 double bad_threshold_px) {
  if (disparity_px.type() != CV_32FC1 || gt_px.type() != CV_32FC1) {
    throw core::InputError("stereo eval: disparity and ground truth must be float images");
  }
  if (disparity_px.size() != gt_px.size()) {
    throw core::InputError("stereo eval: disparity is " + std::to_string(disparity_px.cols) + "x" +
                           std::to_string(disparity_px.rows) + " but the ground truth is " +
                           std::to_string(gt_px.cols) + "x" + std::to_string(gt_px.rows));
  }
  StereoMetrics m;
  long long bad = 0;
  double err_sum = 0;
  for (int y = 0; y < gt_px.rows; ++y) {
    const float* d = disparity_px.ptr<float>(y);
    const float* g = gt_px.ptr<float>(y);
    for (int x = 0; x < gt_px.cols; ++x) {
      if (!std::isfinite(g[x])) continue;
      ++m.gt_px;
      if (!std::isfinite(d[x])) continue;
      ++m.evaluated_px;
      const double e = std::abs(static_cast<double>(d[x]) - g[x]);
      err_sum += e;
      if (e > bad_threshold_px) ++bad;
    }
  }
  if (m.gt_px > 0) m.density = static_cast<double>(m.evaluated_px) / m.gt_px;
  if (m.evaluated_px > 0) {
    m.bad_2_pct = 100.0 * bad / m.evaluated_px;
    m.avg_err_px = err_sum / m.evaluated_px;
  }
  return m;
}

}  // namespace thicket::perception
