#include "thicket/odometry/flow_odometry.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/statistics.h"
#include "thicket/odometry/whole_image_flow.h"

namespace thicket::odometry {

using core::Mat3;
using core::Vec2;
using core::Vec3;

void describe(core::ConfigSchema& s, const std::string& p, FlowOdometryOptions& o) {
  s.add(p + ".grid_cols", &o.grid_cols, "", "feature cells across the image centre").min(1).max(64);
  s.add(p + ".grid_rows", &o.grid_rows, "", "feature cells down the image centre").min(1).max(64);
  s.add(p + ".grid_spacing_px", &o.grid_spacing_px, "px",
        "side of a feature cell (distance between cell centres)")
      .min(2)
      .max(256);
  s.add(p + ".quality_level", &o.quality_level, "",
        "a cell whose strongest corner response (Shi-Tomasi minimum eigenvalue) is below this "
        "share of the frame's strongest is not tracked ...")
      .min(0)
      .max(1);
  s.add(p + ".min_features", &o.min_features, "",
        "... unless fewer cells pass: then the strongest this many are")
      .min(1)
      .max(4096);
  s.add(p + ".flat_field_sigma_px", &o.flat_field_sigma_px, "px",
        "each frame is divided by its local mean (at this scale) before tracking: vignetting "
        "and exposure steps, which do not move with the ground, no longer pull the flow toward "
        "zero (0: not divided)")
      .min(0)
      .max(200);
  s.add(p + ".smooth_sigma_px", &o.smooth_sigma_px, "px",
        "... then smoothed by a Gaussian of this sigma: the sensor's noise out of the gradients "
        "of faint texture (0: not smoothed)")
      .min(0)
      .max(20);
  s.add(p + ".window_px", &o.window_px, "px", "side of the Lucas-Kanade window (odd)")
      .min(3)
      .max(99);
  s.check(p + ".window_px", "must be odd", [&o] { return o.window_px % 2 == 1; });
  s.add(p + ".pyramid_levels", &o.pyramid_levels, "", "pyramid levels above the image")
      .min(0)
      .max(6);
  s.add(p + ".search_margin_px", &o.search_margin_px, "px",
        "pyramids cover the grid, its windows and this margin (the largest motion tracked)")
      .min(0);
  s.add(p + ".max_iterations", &o.max_iterations, "", "Lucas-Kanade iterations per level")
      .min(1)
      .max(100);
  s.add(p + ".epsilon_px", &o.epsilon_px, "px", "Lucas-Kanade stops below this step").min(0, true);
  s.add(p + ".min_eigenvalue", &o.min_eigenvalue, "",
        "OpenCV minEigThreshold, the noise floor: windows with a smaller normalised gradient "
        "eigenvalue are not tracked")
      .min(0);
  s.add(p + ".min_tracked", &o.min_tracked, "", "fewer features tracked than this: low_texture")
      .min(1)
      .max(4096);
  s.add(p + ".outlier_mad_k", &o.outlier_mad_k, "",
        "a flow vector farther from the median than k robust sigmas (1.4826 MAD) is an outlier")
      .min(0, true);
  s.add(p + ".outlier_floor_px", &o.outlier_floor_px, "px",
        "... and farther than this (the robust sigma of a uniform field is near 0)")
      .min(0);
  s.add(p + ".min_inlier_fraction", &o.min_inlier_fraction, "",
        "fewer inliers than this share of the tracked points: high_variance")
      .min(0)
      .max(1);
  s.add(p + ".max_flow_std_px", &o.max_flow_std_px, "px",
        "standard deviation of the inlier flow above this: high_variance, no update")
      .min(0, true);
  s.add(p + ".whole_image", &o.whole_image, "",
        "align the whole image (one Lucas-Kanade window as large as the frame) when the "
        "features fail");
  s.add(p + ".whole_image_min_correlation", &o.whole_image_min_correlation, "",
        "whole-image alignment whose correlation (zero-mean normalised) is lower: no "
        "measurement")
      .min(0)
      .max(1);
  s.add(p + ".whole_image_min_contrast", &o.whole_image_min_contrast, "grey levels",
        "grey standard deviation of the frame as tracked (divided and smoothed) below this: no "
        "whole-image alignment")
      .min(0);
  s.add(p + ".whole_image_max_iterations", &o.whole_image_max_iterations, "",
        "Lucas-Kanade iterations per pyramid level of the whole-image alignment")
      .min(1)
      .max(1000);
  s.add(p + ".whole_image_smooth_sigma_px", &o.whole_image_smooth_sigma_px, "px",
        "the whole-image alignment's frames are the tracked ones smoothed further by a Gaussian "
        "of this sigma: the noise's gradients, which would pull its shift toward zero, averaged "
        "out over the many pixels it uses (0: as tracked)")
      .min(0)
      .max(20);
  s.add(p + ".velocity_gain", &o.velocity_gain, "",
        "share of a measured velocity's difference from the IMU prediction taken (1: the "
        "measurement alone)")
      .min(0, true)
      .max(1);
  s.add(p + ".gyro_bias_tau_s", &o.gyro_bias_tau_s, "s",
        "time constant of the gyro's bias about the camera axis, from the rotation the "
        "de-rotated flow keeps (0: not estimated; a tilted camera's translation fools the fit)")
      .min(0)
      .max(600);
  s.add(p + ".max_gyro_bias_rad_s", &o.max_gyro_bias_rad_s, "rad/s",
        "bound of the flow's correction of the gyro bias about the camera axis")
      .min(0)
      .max(1);
  s.add(p + ".gyro_check_tau_s", &o.gyro_check_tau_s, "s",
        "time constant of the mean turn rate the de-rotated flow keeps (the gyro check)")
      .min(0.01)
      .max(600);
  s.add(p + ".gyro_check_rad_s", &o.gyro_check_rad_s, "rad/s",
        "that mean beyond this: the gyro disagrees with the flow, reported (0: no check)")
      .min(0)
      .max(1);
  s.add(p + ".accel_bias_tau_s", &o.accel_bias_tau_s, "s",
        "time constant of the accelerometer bias estimate")
      .min(0, true);
  s.add(p + ".max_inertial_s", &o.max_inertial_s, "s",
        "the IMU carries the velocity this long without a measurement (0: never)")
      .min(0)
      .max(60);
  s.add(p + ".decay", &o.decay, "", "velocity factor per update beyond max_inertial_s")
      .min(0)
      .max(1);
  s.add(p + ".derotate", &o.derotate, "", "take the rotation measured by the gyro out of the flow");
  s.add(p + ".min_range_m", &o.min_range_m, "m", "sonar readings nearer than this: no_range")
      .min(0);
  s.add(p + ".max_range_m", &o.max_range_m, "m", "sonar readings farther than this: no_range")
      .min(0, true);
  s.check(p + ".min_range_m", "must be less than max_range_m",
          [&o] { return o.min_range_m < o.max_range_m; });
  s.add(p + ".max_sonar_age_s", &o.max_sonar_age_s, "s",
        "last valid sonar reading older than this: no_range")
      .min(0, true);
  s.add(p + ".sonar_gate_m", &o.sonar_gate_m, "m",
        "a sonar reading this far from the predicted height is a spike and not used, until "
        "no reading has been used for max_sonar_age_s (0: no gate)")
      .min(0)
      .max(100);
  s.add(p + ".height_alpha", &o.height_alpha, "",
        "alpha-beta filter of the sonar height: position gain (1: raw readings)")
      .min(0, true)
      .max(1);
  s.add(p + ".height_beta", &o.height_beta, "",
        "alpha-beta filter of the sonar height: rate gain (0: no vertical motion)")
      .min(0)
      .max(2);
  describe(s, p + ".attitude", o.attitude);
}

const char* to_string(Quality q) {
  switch (q) {
    case Quality::kOk:
      return "ok";
    case Quality::kLowTexture:
      return "low_texture";
    case Quality::kHighVariance:
      return "high_variance";
    case Quality::kNoRange:
      return "no_range";
    case Quality::kWholeImage:
      return "whole_image";
    case Quality::kInertial:
      return "inertial";
  }
  return "?";
}

bool measured(Quality q) { return q == Quality::kOk || q == Quality::kWholeImage; }

FlowOdometry::FlowOdometry(const FlowOdometryOptions& opts, const core::PinholeCamera& camera)
    : opts_(core::validated(opts, "odometry.flow")), camera_(camera), attitude_(opts.attitude) {
  const auto& k = camera_.intrinsics();
  // OpenCV pixel coordinates have pixel centres at integers; the camera model at + 0.5.
  const double cx = k.cx_px - 0.5, cy = k.cy_px - 0.5;
  const double half_w = 0.5 * (opts_.grid_cols - 1) * opts_.grid_spacing_px;
  const double half_h = 0.5 * (opts_.grid_rows - 1) * opts_.grid_spacing_px;
  const int half_win = opts_.window_px / 2;
  if (cx - half_w - half_win < 0 || cx + half_w + half_win > k.width_px - 1 ||
      cy - half_h - half_win < 0 || cy + half_h + half_win > k.height_px - 1) {
    throw core::InputError(
        "odometry.flow: a grid of " + std::to_string(opts_.grid_cols) + "x" +
        std::to_string(opts_.grid_rows) + " points " + std::to_string(opts_.grid_spacing_px) +
        " px apart with a " + std::to_string(opts_.window_px) + " px window does not fit into " +
        std::to_string(k.width_px) + "x" + std::to_string(k.height_px) + " images");
  }
  for (int r = 0; r < opts_.grid_rows; ++r) {
    for (int c = 0; c < opts_.grid_cols; ++c) {
      grid_.emplace_back(static_cast<float>(cx - half_w + c * opts_.grid_spacing_px),
                         static_cast<float>(cy - half_h + r * opts_.grid_spacing_px));
    }
  }
  const int margin = half_win + opts_.search_margin_px + 1;
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - half_w)) - margin);
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - half_h)) - margin);
  const int x1 = std::min(k.width_px, static_cast<int>(std::ceil(cx + half_w)) + margin + 1);
  const int y1 = std::min(k.height_px, static_cast<int>(std::ceil(cy + half_h)) + margin + 1);
  roi_ = cv::Rect(x0, y0, x1 - x0, y1 - y0);
  // Cells around the grid points, on the level features are chosen on (the second above the
  // image, or the highest there is), kept inside the image by the window.
  const int scale = 1 << std::min(opts_.pyramid_levels, 2);
  const int level_w = (roi_.width + scale - 1) / scale, level_h = (roi_.height + scale - 1) / scale;
  const cv::Rect inside(cv::Point(half_win / scale, half_win / scale),
                        cv::Point(level_w - half_win / scale, level_h - half_win / scale));
  const int half_cell = std::max(1, opts_.grid_spacing_px / (2 * scale));
  for (const auto& g : grid_) {
    const int gx = static_cast<int>(std::lround((g.x - roi_.x) / scale));
    const int gy = static_cast<int>(std::lround((g.y - roi_.y) / scale));
    cv::Rect cell(gx - half_cell, gy - half_cell, 2 * half_cell, 2 * half_cell);
    cell &= inside;
    if (cell.empty()) cell = cv::Rect(gx, gy, 1, 1);
    cells_.push_back(cell);
  }
}

namespace {

// grey / its local mean, 128 at the mean; the mean at the scale sigma_px. A camera's
// vignetting darkens the corners, and its exposure steps the whole frame; neither moves
// with the ground, and on faint texture their gradients pulled the tracked flow toward
// zero (docs/results.md, "Under the realistic camera"). Every frame is divided alike, and
// the division commutes with a shift of the ground (away from the borders), so that the
// two frames of a pair keep their brightness constancy.
// f and mean: scratch, kept by the caller between frames.
void flat_field(cv::Mat& grey, double sigma_px, cv::Mat& f, cv::Mat& mean) {
  grey.convertTo(f, CV_32F);
  // Two box means of width sigma sqrt(6): the variance of a Gaussian of sigma, at a cost
  // that does not grow with it.
  const int w = static_cast<int>(std::lround(sigma_px * std::sqrt(6.0))) | 1;
  cv::blur(f, mean, cv::Size(w, w));
  cv::blur(mean, mean, cv::Size(w, w));
  mean += 1.0;  // a black frame stays black
  cv::divide(f, mean, grey, 128.0, CV_8U);
}

// The turn about the camera axis left in the de-rotated flow, fitted beside the ground
// plane's flow: in normalised coordinates q, a point of the plane with normal n (camera frame)
// has inverse depth proportional to s(q) = 1 + (n_x q_x + n_y q_y) / n_z, and the camera's
// translation moves it by a s(q) along the image and b q s(q) along the axis; g = a s + b q s +
// theta (-q_y, q_x) by least squares. Nothing for a camera that does not look at the ground
// or too few inliers.
std::optional<double> ground_plane_turn(const std::vector<cv::Point2f>& from,
                                        const std::vector<Vec2>& flow,
                                        const std::vector<char>& inlier,
                                        const core::PinholeIntrinsics& k, const Mat3& R_odom_camera,
                                        int min_inliers) {
  const Vec3 n = R_odom_camera.row(2).transpose();  // the ground's normal, camera frame
  if (!(std::abs(n.z()) > 0.5)) return std::nullopt;
  Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();
  Eigen::Vector4d Atg = Eigen::Vector4d::Zero();
  int count = 0;
  for (std::size_t i = 0; i < flow.size(); ++i) {
    if (!inlier[i]) continue;
    const Vec2 q((from[i].x + 0.5 - k.cx_px) / k.fx_px, (from[i].y + 0.5 - k.cy_px) / k.fy_px);
    const Vec2 g(flow[i].x() / k.fx_px, flow[i].y() / k.fy_px);
    const double sq = 1.0 + (n.x() * q.x() + n.y() * q.y()) / n.z();
    // Unknowns (a_x, a_y, theta, b); one row per flow component.
    const Eigen::Vector4d rx(sq, 0, -q.y(), q.x() * sq), ry(0, sq, q.x(), q.y() * sq);
    AtA += rx * rx.transpose() + ry * ry.transpose();
    Atg += rx * g.x() + ry * g.y();
    ++count;
  }
  if (count < min_inliers) return std::nullopt;
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(AtA);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9)) return std::nullopt;
  const double theta = ldlt.solve(Atg)[2];
  if (!std::isfinite(theta)) return std::nullopt;
  return theta;
}

}  // namespace

// The rotation about the principal point left in the de-rotated flow: in normalised
// coordinates q (centred over the inliers), the least-squares angle theta of the flow
// g = a + theta (-q.y, q.x). De-rotation takes out the gyro's rotation, whose rate carries
// the bias error e; the image then keeps a turn of theta = e dt about the camera axis, and the
// estimate moves by e dt / tau = theta / tau.
void FlowOdometry::estimate_gyro_bias(const std::vector<cv::Point2f>& from,
                                      const std::vector<Vec2>& flow,
                                      const std::vector<char>& inlier, const Mat3& R_bc) {
  const auto& k = camera_.intrinsics();
  // One pass of sums; the centring comes after: sum a x b = sum q x g - n mq x mg.
  Vec2 sq = Vec2::Zero(), sg = Vec2::Zero();
  double sqg = 0, sqq = 0;
  int n = 0;
  for (std::size_t i = 0; i < flow.size(); ++i) {
    if (!inlier[i]) continue;
    const Vec2 q((from[i].x + 0.5 - k.cx_px) / k.fx_px, (from[i].y + 0.5 - k.cy_px) / k.fy_px);
    const Vec2 g(flow[i].x() / k.fx_px, flow[i].y() / k.fy_px);
    sq += q, sg += g;
    sqg += q.x() * g.y() - q.y() * g.x();
    sqq += q.squaredNorm();
    ++n;
  }
  if (n < opts_.min_tracked) return;
  const double cross = sqg - (sq.x() * sg.y() - sq.y() * sg.x()) / n;
  const double norm = sqq - sq.squaredNorm() / n;
  if (!(norm > 1e-6)) return;
  const double theta = cross / norm;
  Vec3 bias = attitude_.gyro_bias_rad_s() + R_bc * Vec3(0, 0, theta / opts_.gyro_bias_tau_s);
  // Bounded about the calibration, along the camera axis.
  const Vec3 axis = R_bc.col(2);
  const double along = (bias - calibrated_gyro_bias_rad_s_).dot(axis);
  const double bound = opts_.max_gyro_bias_rad_s;
  if (std::abs(along) > bound) bias -= (along - std::copysign(bound, along)) * axis;
  attitude_.set_gyro_bias(bias);
}

core::Vec3 FlowOdometry::calibrate_gyro(const std::vector<core::ImuSample>& at_rest) {
  if (at_rest.empty()) throw core::InputError("odometry: gyro calibration needs samples at rest");
  Vec3 sum = Vec3::Zero();
  for (const auto& s : at_rest) sum += s.gyro_rad_s;
  const Vec3 bias = sum / static_cast<double>(at_rest.size());
  attitude_.set_gyro_bias(bias);
  calibrated_gyro_bias_rad_s_ = bias;
  return bias;
}

void FlowOdometry::add_imu(const core::ImuSample& sample) {
  attitude_.add(sample);
  const double dt = sample.t_s - imu_t_s_;
  if (has_imu_ && dt > 0 && dt < 0.1 && sample.accel_m_s2.allFinite()) {
    // Specific force turned into the odometry frame, gravity taken off.
    const Vec3 a = attitude_.R_odom_body(sample.t_s) * (sample.accel_m_s2 - accel_bias_m_s2_) -
                   Vec3(0, 0, opts_.attitude.gravity_m_s2);
    dv_since_frame_m_s_ += a * dt;
  }
  has_imu_ = true;
  imu_t_s_ = sample.t_s;
}

std::vector<cv::Point2f> FlowOdometry::features() const {
  std::vector<cv::Point2f> out;
  out.reserve(prev_features_.size());
  const cv::Point2f tl(static_cast<float>(roi_.x), static_cast<float>(roi_.y));
  for (const auto& p : prev_features_) out.push_back(p + tl);
  return out;
}

void FlowOdometry::choose_features() {
  // Shi-Tomasi response on a level of the pyramid: a sixteenth of the pixels at level 2.
  const int level = std::min(opts_.pyramid_levels, 2);
  const int scale = 1 << level;
  const int block = std::max(3, (opts_.window_px / scale) | 1);
  cv::cornerMinEigenVal(pyramid_[2 * static_cast<std::size_t>(level)], response_, block, 3);
  best_.clear();
  float strongest = 0;
  for (const auto& cell : cells_) {
    float v = 0;
    cv::Point loc(cell.x, cell.y);
    for (int y = cell.y; y < cell.y + cell.height; ++y) {
      const float* row = response_.ptr<float>(y);
      for (int x = cell.x; x < cell.x + cell.width; ++x) {
        if (row[x] > v) v = row[x], loc = cv::Point(x, y);
      }
    }
    if (!(v > 0)) continue;  // flat: nothing to track
    strongest = std::max(strongest, v);
    best_.emplace_back(
        v, cv::Point2f(static_cast<float>(loc.x * scale), static_cast<float>(loc.y * scale)));
  }
  std::stable_sort(best_.begin(), best_.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  const double threshold = opts_.quality_level * strongest;
  prev_features_.clear();
  for (std::size_t i = 0; i < best_.size(); ++i) {
    if (best_[i].first < threshold && static_cast<int>(i) >= opts_.min_features) break;
    prev_features_.push_back(best_[i].second);
  }
}

void FlowOdometry::add_sonar(const core::SonarReading& r) {
  if (!r.valid || !std::isfinite(r.range_m) || r.range_m < opts_.min_range_m ||
      r.range_m > opts_.max_range_m) {
    has_range_ = false;  // the latest reading governs: out of range means no scale now
    return;
  }
  const double cos_tilt = attitude_.R_odom_body(r.t_s)(2, 2);
  if (cos_tilt < 0.1) {
    has_range_ = false;
    return;
  }
  const double h = r.range_m * cos_tilt;  // range along the body's down axis, flat ground
  const double dt = r.t_s - height_t_s_;
  if (!has_range_ || !(dt > 0) || dt > opts_.max_sonar_age_s) {
    height_m_ = h;
    height_rate_m_s_ = 0;
  } else {
    const double predicted = height_m_ + height_rate_m_s_ * dt;
    const double residual = h - predicted;
    if (opts_.sonar_gate_m > 0 && std::abs(residual) > opts_.sonar_gate_m) {
      ++sonar_spikes_;  // the height stays predicted; a lasting change is taken once stale
      return;
    }
    height_m_ = predicted + opts_.height_alpha * residual;
    height_rate_m_s_ += opts_.height_beta * residual / dt;
  }
  height_t_s_ = r.t_s;
  has_range_ = true;
}

void FlowOdometry::reset_tracking() {
  has_prev_ = false;
  // Frame times may start again (a recording replayed): the kept smoothed view is stale.
  whole_t_s_ = std::numeric_limits<double>::quiet_NaN();
}

std::optional<double> FlowOdometry::height_m(core::Seconds t_s) const {
  if (!has_range_ || t_s - height_t_s_ > opts_.max_sonar_age_s) return std::nullopt;
  return height_m_ + height_rate_m_s_ * (t_s - height_t_s_);
}

std::optional<double> FlowOdometry::camera_height_m(core::Seconds t_s,
                                                    const Mat3& R_odom_body) const {
  if (!has_range_ || t_s - height_t_s_ > opts_.max_sonar_age_s) return std::nullopt;
  // The filtered body height, carried to t_s at its rate; the camera sits at its mount.
  const double h = height_m_ + height_rate_m_s_ * (t_s - height_t_s_) +
                   (R_odom_body * camera_.T_body_camera().translation()).z();
  if (!(h > 0.01)) return std::nullopt;
  return h;
}

std::optional<FlowUpdate> FlowOdometry::add_frame(core::Seconds t_s, const cv::Mat& image) {
  const auto& k = camera_.intrinsics();
  if (image.cols != k.width_px || image.rows != k.height_px) {
    throw core::InputError("odometry: frame is " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) + " but the downward camera is " +
                           std::to_string(k.width_px) + "x" + std::to_string(k.height_px));
  }
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1) {
    throw core::InputError("odometry: frames must be 8-bit grey or BGR");
  }
  if (has_prev_ && !(t_s > prev_t_s_)) {
    throw core::InputError("odometry: frame time " + std::to_string(t_s) +
                           " s is not after the previous frame's " + std::to_string(prev_t_s_) +
                           " s");
  }
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image(roi_), grey_, cv::COLOR_BGR2GRAY);
  } else {
    image(roi_).copyTo(grey_);
  }
  if (opts_.flat_field_sigma_px > 0) {
    flat_field(grey_, opts_.flat_field_sigma_px, flat_f_, flat_mean_);
  }
  if (opts_.smooth_sigma_px > 0) {
    cv::GaussianBlur(grey_, grey_, cv::Size(0, 0), opts_.smooth_sigma_px);
  }
  const cv::Size win(opts_.window_px, opts_.window_px);
  cv::buildOpticalFlowPyramid(grey_, pyramid_, win, opts_.pyramid_levels, true);

  const Mat3 R_ob1 = attitude_.R_odom_body(t_s);
  const Mat3 R_g1 = attitude_.gyro_rotation(t_s);
  const std::optional<double> h1 = camera_height_m(t_s, R_ob1);
  const Vec3 t_bc = camera_.T_body_camera().translation();
  const Mat3& R_bc = camera_.T_body_camera().linear();
  const Vec3 dv_imu = dv_since_frame_m_s_;
  dv_since_frame_m_s_.setZero();

  auto finish = [&](core::Seconds t) {
    choose_features();
    std::swap(prev_pyramid_, pyramid_);
    prev_t_s_ = t;
    prev_R_gyro_ = R_g1;
    prev_R_odom_body_ = R_ob1;
    prev_height_m_ = h1;
    T_odom_body_.linear() = R_ob1;
  };
  if (!has_prev_) {
    has_prev_ = true;
    if (!has_pose_) {
      has_pose_ = true;
      T_odom_body_.setIdentity();
      t_first_s_ = t_s;
    }
    finish(t_s);
    return std::nullopt;
  }

  FlowUpdate u;
  u.t_s = t_s;
  u.dt_s = t_s - prev_t_s_;
  u.grid_points = static_cast<int>(prev_features_.size());
  // Rotation of the camera from the previous frame to this one, from the gyro alone.
  const Mat3 R_c0c1 = opts_.derotate
                          ? Mat3(R_bc.transpose() * (prev_R_gyro_.transpose() * R_g1) * R_bc)
                          : Mat3::Identity();
  auto ray = [&](const cv::Point2f& p) { return camera_.direction(Vec2(p.x + 0.5, p.y + 0.5)); };
  auto pixel = [&](const Vec3& d) {  // OpenCV pixel of a camera-frame direction (z > 0)
    return Vec2(k.fx_px * d.x() / d.z() + k.cx_px - 0.5, k.fy_px * d.y() / d.z() + k.cy_px - 0.5);
  };
  const cv::Point2f tl(static_cast<float>(roi_.x), static_cast<float>(roi_.y));
  // Where the rotation and the last translational flow would take a pixel (ROI coordinates).
  auto predicted = [&](const cv::Point2f& p_roi) {
    const cv::Point2f p = p_roi + tl;
    const Vec3 d1 = R_c0c1.transpose() * ray(p);
    Vec2 guess(p.x, p.y);
    if (d1.z() > 0.1) guess = pixel(d1);
    guess += prev_flow_px_;
    return cv::Point2f(static_cast<float>(guess.x()), static_cast<float>(guess.y())) - tl;
  };

  // Pairs of pixels (previous frame, current frame; image coordinates) and their de-rotated
  // flow: the tracked pixel seen with the previous frame's orientation, minus the start.
  std::vector<cv::Point2f> from, to;
  std::vector<Vec2> flow;
  auto add_pair = [&](const cv::Point2f& p0, const cv::Point2f& p1) {
    if (!std::isfinite(p1.x) || !std::isfinite(p1.y) || p1.x < 0 || p1.y < 0 ||
        p1.x > k.width_px - 1 || p1.y > k.height_px - 1) {
      return;
    }
    const Vec3 d = R_c0c1 * ray(p1);
    if (d.z() < 0.1) return;
    from.push_back(p0);
    to.push_back(p1);
    flow.push_back(pixel(d) - Vec2(p0.x, p0.y));
  };

  if (!prev_features_.empty()) {
    next_pts_.resize(prev_features_.size());
    for (std::size_t i = 0; i < prev_features_.size(); ++i) {
      next_pts_[i] = predicted(prev_features_[i]);
    }
    cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid_, prev_features_, next_pts_, status_, err_, win,
                             opts_.pyramid_levels,
                             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                              opts_.max_iterations, opts_.epsilon_px),
                             cv::OPTFLOW_USE_INITIAL_FLOW, opts_.min_eigenvalue);
    for (std::size_t i = 0; i < prev_features_.size(); ++i) {
      if (status_[i]) add_pair(prev_features_[i] + tl, next_pts_[i] + tl);
    }
  }
  u.tracked = static_cast<int>(flow.size());

  std::vector<char> inlier(flow.size(), 0);
  if (!flow.empty()) {
    std::vector<double> fx(flow.size()), fy(flow.size()), r(flow.size());
    for (std::size_t i = 0; i < flow.size(); ++i) fx[i] = flow[i].x(), fy[i] = flow[i].y();
    const Vec2 med(core::median(std::move(fx)), core::median(std::move(fy)));
    for (std::size_t i = 0; i < flow.size(); ++i) r[i] = (flow[i] - med).norm();
    const double sigma = 1.4826 * core::median(r);
    const double limit = std::max(opts_.outlier_mad_k * sigma, opts_.outlier_floor_px);
    Vec2 sum = Vec2::Zero();
    for (std::size_t i = 0; i < flow.size(); ++i) {
      if (r[i] <= limit) {
        inlier[i] = 1;
        ++u.inliers;
        sum += flow[i];
      }
    }
    if (u.inliers > 0) {
      u.flow_px = sum / u.inliers;
      double ss = 0;
      for (std::size_t i = 0; i < flow.size(); ++i) {
        if (inlier[i]) ss += (flow[i] - u.flow_px).squaredNorm();
      }
      u.flow_std_px = std::sqrt(ss / u.inliers);
    }
  }

  if (!h1 || !prev_height_m_) {
    u.features = Quality::kNoRange;
  } else if (u.tracked < opts_.min_tracked) {
    u.features = Quality::kLowTexture;
  } else if (u.inliers < opts_.min_inlier_fraction * u.tracked ||
             u.flow_std_px > opts_.max_flow_std_px) {
    u.features = Quality::kHighVariance;
  }
  u.quality = u.features;
  if (u.features == Quality::kOk && opts_.derotate && opts_.gyro_check_rad_s > 0 && u.dt_s > 0) {
    if (const auto theta = ground_plane_turn(from, flow, inlier, camera_.intrinsics(),
                                             prev_R_odom_body_ * R_bc, opts_.min_tracked)) {
      const double a = std::min(1.0, u.dt_s / opts_.gyro_check_tau_s);
      flow_turn_rate_rad_s_ += a * (*theta / u.dt_s - flow_turn_rate_rad_s_);
    }
  }
  if (u.features == Quality::kOk && opts_.derotate && opts_.gyro_bias_tau_s > 0) {
    estimate_gyro_bias(from, flow, inlier, R_bc);
  }

  if (u.features != Quality::kOk && u.features != Quality::kNoRange && opts_.whole_image) {
    // Too few features: the flow of the whole image, taken at the ROI's centre.
    const auto tic = std::chrono::steady_clock::now();
    const cv::Point2f c0(0.5f * static_cast<float>(roi_.width - 1),
                         0.5f * static_cast<float>(roi_.height - 1));
    const cv::Mat* prev = &prev_pyramid_[0];
    const cv::Mat* cur = &pyramid_[0];
    if (const double sigma = opts_.whole_image_smooth_sigma_px; sigma > 0) {
      // The previous frame's view is kept when that frame was aligned too (the usual case on
      // faint ground: whole-image updates come in runs).
      if (whole_t_s_ == prev_t_s_) {
        std::swap(whole_prev_, whole_cur_);
      } else {
        cv::GaussianBlur(prev_pyramid_[0], whole_prev_, cv::Size(0, 0), sigma);
      }
      cv::GaussianBlur(pyramid_[0], whole_cur_, cv::Size(0, 0), sigma);
      whole_t_s_ = t_s;
      prev = &whole_prev_, cur = &whole_cur_;
    }
    const auto shift =
        whole_image_shift(*prev, *cur, predicted(c0) - c0, opts_.search_margin_px,
                          opts_.pyramid_levels, opts_.whole_image_max_iterations,
                          opts_.whole_image_min_contrast, opts_.whole_image_min_correlation);
    u.whole_image_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic).count();
    if (shift) {
      from.clear(), to.clear(), flow.clear();
      add_pair(c0 + tl, c0 + shift->shift_px + tl);
      if (!flow.empty()) {
        inlier.assign(1, 1);
        u.flow_px = flow[0];
        u.flow_std_px = 0;
        u.correlation = shift->correlation;
        u.quality = Quality::kWholeImage;
      }
    }
  }

  Vec3 dp = Vec3::Zero();
  const Vec3 v_before = v_odom_m_s_;
  bool took = false;
  if (measured(u.quality)) {
    // Metric displacement of the camera: each inlier's ground point, found along its ray
    // from the previous camera, seen along its ray from the current one.
    const Mat3 R_oc0 = prev_R_odom_body_ * R_bc;
    const Mat3 R_oc1 = R_oc0 * R_c0c1;
    const double h0 = *prev_height_m_;
    Vec2 sum = Vec2::Zero();
    int n = 0;
    for (std::size_t i = 0; i < flow.size(); ++i) {
      if (!inlier[i]) continue;
      const Vec3 r0 = R_oc0 * ray(from[i]);
      const Vec3 r1 = R_oc1 * ray(to[i]);
      if (r0.z() > -0.05 || r1.z() > -0.05) continue;  // looking at the horizon
      const Vec3 ground = h0 / -r0.z() * r0;
      const Vec3 dc = ground - *h1 / -r1.z() * r1;
      sum += dc.head<2>();
      ++n;
    }
    if (n > 0) {
      const Vec3 dc(sum.x() / n, sum.y() / n, *h1 - h0);
      dp = dc - (R_ob1 - prev_R_odom_body_) * t_bc;
      // Vertically, the filtered rate: a step of the filtered height when a reading arrives
      // is noise, not motion.
      dp.z() = height_rate_m_s_ * u.dt_s;
      const Vec3 v_meas = dp / u.dt_s;
      if (has_imu_ && carried_) {
        // The IMU's prediction corrected by the measurement; a lasting difference between
        // the two is the accelerometer's bias.
        Vec3 e = v_meas - (v_before + dv_imu);
        e.z() = 0;
        if (measured_last_) accel_bias_m_s2_ -= R_ob1.transpose() * e / opts_.accel_bias_tau_s;
        v_odom_m_s_ = v_before + dv_imu + opts_.velocity_gain * e;
        v_odom_m_s_.z() = v_meas.z();
      } else {
        v_odom_m_s_ = v_meas;
      }
      prev_flow_px_ = u.flow_px;
      t_measured_s_ = t_s;
      took = true;
    } else {
      u.quality = u.features == Quality::kOk ? Quality::kHighVariance : u.features;
    }
  }
  measured_last_ = took;
  carried_ = took;
  if (!took) {
    if (has_imu_ && t_s - t_measured_s_ <= opts_.max_inertial_s) {
      carried_ = true;
      // Carried by the IMU: the accelerometer's velocity change, the sonar's vertical rate.
      v_odom_m_s_ = v_before + dv_imu;
      if (h1) v_odom_m_s_.z() = height_rate_m_s_;
      dp = 0.5 * (v_before + v_odom_m_s_) * u.dt_s;
      u.quality = Quality::kInertial;
    } else {
      v_odom_m_s_ *= opts_.decay;
      dp = v_odom_m_s_ * u.dt_s;
      prev_flow_px_ *= opts_.decay;
      u.quality = u.features == Quality::kOk ? Quality::kHighVariance : u.features;
    }
  }
  T_odom_body_.translation() += dp;
  u.since_measured_s = took ? 0.0 : t_s - std::max(t_measured_s_, t_first_s_);
  u.height_m = h1.value_or(0.0);
  finish(t_s);
  u.v_odom_m_s = v_odom_m_s_;
  u.T_odom_body = T_odom_body_;
  return u;
}

}  // namespace thicket::odometry
