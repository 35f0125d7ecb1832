#include "thicket/odometry/flow_odometry.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/statistics.h"

namespace thicket::odometry {

using core::Mat3;
using core::Vec2;
using core::Vec3;

void describe(core::ConfigSchema& s, const std::string& p, FlowOdometryOptions& o) {
  s.add(p + ".grid_cols", &o.grid_cols, "", "grid points across the image centre").min(1).max(64);
  s.add(p + ".grid_rows", &o.grid_rows, "", "grid points down the image centre").min(1).max(64);
  s.add(p + ".grid_spacing_px", &o.grid_spacing_px, "px", "distance between grid points")
      .min(1)
      .max(256);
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
        "OpenCV minEigThreshold: windows with a smaller normalised gradient eigenvalue are "
        "not tracked")
      .min(0);
  s.add(p + ".min_tracked_fraction", &o.min_tracked_fraction, "",
        "fewer grid points tracked than this share: low_texture")
      .min(0)
      .max(1);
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
  s.add(p + ".decay", &o.decay, "", "velocity factor per update without a measurement")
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
  }
  return "?";
}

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
}

core::Vec3 FlowOdometry::calibrate_gyro(const std::vector<core::ImuSample>& at_rest) {
  if (at_rest.empty()) throw core::InputError("odometry: gyro calibration needs samples at rest");
  Vec3 sum = Vec3::Zero();
  for (const auto& s : at_rest) sum += s.gyro_rad_s;
  const Vec3 bias = sum / static_cast<double>(at_rest.size());
  attitude_.set_gyro_bias(bias);
  return bias;
}

void FlowOdometry::add_imu(const core::ImuSample& sample) { attitude_.add(sample); }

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
    height_m_ = predicted + opts_.height_alpha * residual;
    height_rate_m_s_ += opts_.height_beta * residual / dt;
  }
  height_t_s_ = r.t_s;
  has_range_ = true;
}

void FlowOdometry::reset_tracking() { has_prev_ = false; }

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
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image(roi_), grey_, cv::COLOR_BGR2GRAY);
  } else if (image.type() == CV_8UC1) {
    image(roi_).copyTo(grey_);
  } else {
    throw core::InputError("odometry: frames must be 8-bit grey or BGR");
  }
  if (has_prev_ && !(t_s > prev_t_s_)) {
    throw core::InputError("odometry: frame time " + std::to_string(t_s) +
                           " s is not after the previous frame's " + std::to_string(prev_t_s_) +
                           " s");
  }
  const cv::Size win(opts_.window_px, opts_.window_px);
  cv::buildOpticalFlowPyramid(grey_, pyramid_, win, opts_.pyramid_levels, true);

  const Mat3 R_ob1 = attitude_.R_odom_body(t_s);
  const Mat3 R_g1 = attitude_.gyro_rotation(t_s);
  const std::optional<double> h1 = camera_height_m(t_s, R_ob1);
  const Vec3 t_bc = camera_.T_body_camera().translation();
  const Mat3& R_bc = camera_.T_body_camera().linear();

  auto finish = [&](core::Seconds t) {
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
    }
    finish(t_s);
    return std::nullopt;
  }

  FlowUpdate u;
  u.t_s = t_s;
  u.dt_s = t_s - prev_t_s_;
  u.grid_points = static_cast<int>(grid_.size());
  // Rotation of the camera from the previous frame to this one, from the gyro alone.
  const Mat3 R_c0c1 = opts_.derotate
                          ? Mat3(R_bc.transpose() * (prev_R_gyro_.transpose() * R_g1) * R_bc)
                          : Mat3::Identity();
  auto ray = [&](const cv::Point2f& p) { return camera_.direction(Vec2(p.x + 0.5, p.y + 0.5)); };
  auto pixel = [&](const Vec3& d) {  // OpenCV pixel of a camera-frame direction (z > 0)
    return Vec2(k.fx_px * d.x() / d.z() + k.cx_px - 0.5, k.fy_px * d.y() / d.z() + k.cy_px - 0.5);
  };

  // Start each point where the rotation and the last translational flow would take it.
  const cv::Point2f tl(static_cast<float>(roi_.x), static_cast<float>(roi_.y));
  std::vector<cv::Point2f> prev_pts(grid_.size());
  next_pts_.resize(grid_.size());
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    prev_pts[i] = grid_[i] - tl;
    const Vec3 d1 = R_c0c1.transpose() * ray(grid_[i]);
    Vec2 guess(grid_[i].x, grid_[i].y);
    if (d1.z() > 0.1) guess = pixel(d1);
    guess += prev_flow_px_;
    next_pts_[i] = cv::Point2f(static_cast<float>(guess.x()), static_cast<float>(guess.y())) - tl;
  }
  cv::calcOpticalFlowPyrLK(prev_pyramid_, pyramid_, prev_pts, next_pts_, status_, err_, win,
                           opts_.pyramid_levels,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                            opts_.max_iterations, opts_.epsilon_px),
                           cv::OPTFLOW_USE_INITIAL_FLOW, opts_.min_eigenvalue);

  // De-rotated flow of every tracked point: the tracked pixel seen with the previous
  // frame's orientation, minus the grid point.
  std::vector<Vec2> flow;
  std::vector<std::size_t> index;
  flow.reserve(grid_.size());
  index.reserve(grid_.size());
  for (std::size_t i = 0; i < grid_.size(); ++i) {
    if (!status_[i]) continue;
    const cv::Point2f p1 = next_pts_[i] + tl;
    if (!std::isfinite(p1.x) || !std::isfinite(p1.y) || p1.x < 0 || p1.y < 0 ||
        p1.x > k.width_px - 1 || p1.y > k.height_px - 1) {
      continue;
    }
    const Vec3 d = R_c0c1 * ray(p1);
    if (d.z() < 0.1) continue;
    flow.push_back(pixel(d) - Vec2(grid_[i].x, grid_[i].y));
    index.push_back(i);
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
    u.quality = Quality::kNoRange;
  } else if (u.tracked < opts_.min_tracked_fraction * u.grid_points || u.tracked == 0) {
    u.quality = Quality::kLowTexture;
  } else if (u.inliers < opts_.min_inlier_fraction * u.tracked ||
             u.flow_std_px > opts_.max_flow_std_px) {
    u.quality = Quality::kHighVariance;
  }

  Vec3 dp = Vec3::Zero();
  bool measured = false;
  if (u.quality == Quality::kOk) {
    // Metric displacement of the camera: each inlier's ground point, found along its ray
    // from the previous camera, seen along its ray from the current one.
    const Mat3 R_oc0 = prev_R_odom_body_ * R_bc;
    const Mat3 R_oc1 = R_oc0 * R_c0c1;
    const double h0 = *prev_height_m_;
    Vec2 sum = Vec2::Zero();
    int n = 0;
    for (std::size_t i = 0; i < flow.size(); ++i) {
      if (!inlier[i]) continue;
      const Vec3 r0 = R_oc0 * ray(grid_[index[i]]);
      const Vec3 r1 = R_oc1 * ray(next_pts_[index[i]] + tl);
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
      v_odom_m_s_ = dp / u.dt_s;
      prev_flow_px_ = u.flow_px;
      measured = true;
    } else {
      u.quality = Quality::kHighVariance;
    }
  }
  if (!measured) {
    v_odom_m_s_ *= opts_.decay;
    dp = v_odom_m_s_ * u.dt_s;
    prev_flow_px_ *= opts_.decay;
  }
  T_odom_body_.translation() += dp;
  u.height_m = h1.value_or(0.0);
  finish(t_s);
  u.v_odom_m_s = v_odom_m_s_;
  u.T_odom_body = T_odom_body_;
  return u;
}

}  // namespace thicket::odometry
