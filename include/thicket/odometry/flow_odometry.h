// Relative pose from a downward camera, a gyro and a sonar (Dey, Shankar, Zeng et al.,
// "Vision and Learning for Deliberative Monocular Cluttered Flight", sec. "Pose Estimation",
// after Honegger et al., "An open source and open hardware embedded metric optical flow CMOS
// camera for indoor and outdoor applications", ICRA 2013):
//   1. features are chosen per frame as Shi-Tomasi corners (Shi and Tomasi, "Good features to
//      track", CVPR 1994): in each cell of a grid around the image centre the pixel of the
//      strongest minimum-eigenvalue response, kept when it reaches a share of the frame's
//      strongest response (OpenCV goodFeaturesToTrack's quality level) and in any case the
//      strongest cells up to a minimum count, so that a faint texture is tracked as well as a
//      rich one; pyramidal Lucas-Kanade (OpenCV calcOpticalFlowPyrLK; Bouguet 2000) tracks
//      them from the previous frame into the current one;
//   2. the rotation the gyro measured between the two frames is taken out of each vector
//      (de-rotation: the tracked pixel is re-projected through the inverse camera rotation);
//   3. vectors far from the median (robust sigma from the median absolute deviation) are
//      outliers; when the standard deviation of the rest exceeds a threshold or too few
//      points are left, the whole image is aligned instead (whole_image_flow.h: one
//      Lucas-Kanade window as large as the frame, the flow at the image centre);
//   4. the scale comes from the sonar: the height above the (locally flat) ground is the
//      range times the cosine of the tilt (range along the body's down axis), smoothed with
//      an alpha-beta filter (Kalata 1984) whose rate gives the vertical motion; each vector's
//      ray is intersected with the ground in both frames, which gives the metric camera
//      displacement (for a level camera this is flow * height / focal length);
//   5. between frames the accelerometer, turned by the attitude, predicts the velocity; a
//      measured velocity corrects the prediction and the accelerometer's bias (a
//      complementary filter). Without a measurement the prediction carries the velocity for
//      up to max_inertial_s; beyond that the velocity decays by a constant factor per frame;
//   6. optionally (gyro_bias_tau_s > 0), the gyro's bias about the camera axis (yaw, for a
//      downward camera) is what de-rotation leaves as a rotation of the flow field about the
//      principal point: fitted to the inliers by least squares and fed back into the gyro
//      bias with a time constant (the vision aiding of the gyro as in Mahony et al.'s bias
//      estimate, with the flow in place of a heading sensor). Whether or not, the gyro is
//      checked: the turn left beside the ground plane's flow, averaged, reported beyond
//      gyro_check_rad_s (gyro_disagrees());
//   7. the displacement is integrated with the attitude into the relative pose, and every
//      update carries a quality: measured by the features (ok) or the whole image, carried
//      by the IMU, or, decaying, the reason (low texture, high variance, no range).
// The pose is relative (consistent over a few seconds, as receding horizon needs), in a
// gravity-aligned odometry frame whose x axis is the body's heading at the first IMU sample.
#pragma once

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "thicket/core/camera.h"
#include "thicket/core/geometry.h"
#include "thicket/core/sensor_data.h"
#include "thicket/odometry/attitude_filter.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::odometry {

struct FlowOdometryOptions {
  int grid_cols = 8;                 // feature cells across the image centre
  int grid_rows = 8;                 // feature cells down the image centre
  int grid_spacing_px = 22;          // side of a cell (distance between cell centres)
  double quality_level = 0.05;       // a cell's corner response below this share of the
                                     // frame's strongest: not tracked ...
  int min_features = 24;             // ... unless fewer cells pass: the strongest this many
  double flat_field_sigma_px = 12;   // frames divided by their local mean at this scale
                                     // (vignetting, exposure steps; 0: not divided)
  double smooth_sigma_px = 1.5;      // then smoothed by a Gaussian of this sigma (noise; 0: not)
  int window_px = 15;                // side of the Lucas-Kanade window (odd)
  int pyramid_levels = 2;            // pyramid levels above the image (0: image only)
  int search_margin_px = 24;         // pyramids cover the grid, its windows and this margin
  int max_iterations = 10;           // Lucas-Kanade iterations per level
  double epsilon_px = 0.01;          // Lucas-Kanade stops when the step is below this
  double min_eigenvalue = 1e-6;      // OpenCV minEigThreshold: the noise floor of a window
  int min_tracked = 12;              // fewer features tracked: low texture
  double outlier_mad_k = 3.0;        // outlier: farther from the median than k robust sigmas
  double outlier_floor_px = 0.3;     // ... and farther than this (robust sigma can be ~0)
  double min_inlier_fraction = 0.5;  // fewer inliers among the tracked: high variance
  double max_flow_std_px = 1.0;      // standard deviation of the inlier flow above: high variance
  bool whole_image = true;           // align the whole image when the features fail
  double whole_image_min_correlation = 0.9;  // correlation at the result below: no measurement
  double whole_image_min_contrast = 0.25;    // grey standard deviation below this (of the frame
                                             // as tracked): no measurement
  int whole_image_max_iterations = 20;       // its Lucas-Kanade iterations per level
  double whole_image_smooth_sigma_px = 3;    // its frames smoothed further by this (0: as tracked)
  double velocity_gain = 0.5;                // share of a measurement's velocity innovation taken
  double accel_bias_tau_s = 10.0;            // time constant of the accelerometer bias estimate
  // time constant of the gyro's yaw bias from the flow (0: off; off by default: the fit takes
  // the shear of a tilted camera's translation for a turn, docs/results.md)
  double gyro_bias_tau_s = 0.0;
  double max_gyro_bias_rad_s = 0.1;  // bound of that estimate's change from the calibration
  // The gyro checked against the flow: the mean turn rate the de-rotated flow keeps about the
  // camera axis (the ground plane's flow fitted beside it, so that a tilted camera's
  // translation is not taken for a turn), over gyro_check_tau_s; beyond gyro_check_rad_s the
  // gyro disagrees with the flow (a bias it does not know). A report: the pose is unchanged.
  double gyro_check_tau_s = 3.0;
  double gyro_check_rad_s = 0.025;  // 0: no check
  double max_inertial_s = 3.0;      // the IMU carries the velocity this long without a measurement
  double decay = 0.9;               // velocity factor per update beyond max_inertial_s
  bool derotate = true;             // take the gyro's rotation out of the flow
  double min_range_m = 0.2;         // sonar readings nearer than this: no range
  double max_range_m = 5.0;         // sonar readings farther than this: no range
  double max_sonar_age_s = 0.25;    // last valid reading older than this: no range
  double sonar_gate_m = 1.0;  // a reading this far from the predicted height is a spike (0: none)
  double height_alpha = 0.3;  // alpha-beta filter of the sonar height: position gain
  double height_beta = 0.1;   // ... and rate gain (the rate gives the vertical motion)
  AttitudeFilterOptions attitude;  // odometry.flow.attitude.*
};

void describe(core::ConfigSchema& schema, const std::string& prefix, FlowOdometryOptions& opts);

// What an update rests on. Measured: kOk (the features) and kWholeImage; kInertial: no
// measurement, the IMU carries the velocity; the rest: no measurement for longer than the IMU
// carries, the velocity decays, and the value says why the features failed.
enum class Quality {
  kOk = 0,
  kLowTexture = 1,
  kHighVariance = 2,
  kNoRange = 3,
  kWholeImage = 4,
  kInertial = 5
};
inline constexpr int kQualityCount = 6;
// "ok", "low_texture", "high_variance", "no_range", "whole_image", "inertial".
const char* to_string(Quality q);
// Whether an update of this quality measured the velocity (kOk or kWholeImage).
bool measured(Quality q);

struct FlowUpdate {
  core::Seconds t_s = 0;
  double dt_s = 0;  // time since the previous frame
  Quality quality = Quality::kOk;
  Quality features = Quality::kOk;  // what the features alone gave (kOk, or why they failed)
  core::Vec3 v_odom_m_s =
      core::Vec3::Zero();  // body velocity after the update (measured or decayed)
  core::Pose T_odom_body = core::Pose::Identity();  // relative pose after the update
  core::Vec2 flow_px = core::Vec2::Zero();  // mean (de-rotated) inlier flow, current - previous
  double flow_std_px = 0;                   // standard deviation of the inlier flow
  int grid_points = 0;                      // features tracked from (chosen in the previous frame)
  int tracked = 0;                          // of them, tracked into the current frame
  int inliers = 0;                          // of those, kept by the outlier test
  double height_m = 0;                      // camera height above the ground used (0: none)
  double correlation = 0;                   // kWholeImage: the correlation at the result
  double whole_image_ms = 0;                // time spent aligning the whole image (0: not tried)
  // Time since the last measured update, or since the first frame (0: this one measured).
  double since_measured_s = 0;
};

class FlowOdometry {
 public:
  // `camera` is the downward camera (intrinsics and mount on the body). Throws
  // core::InputError when the grid with its window does not fit into the image.
  FlowOdometry(const FlowOdometryOptions& opts, const core::PinholeCamera& camera);

  // Gyro calibration from samples taken while the vehicle stands still (as autopilots do at
  // boot): their mean rate becomes the bias taken off every later sample; returns it. Throws
  // core::InputError for no samples.
  core::Vec3 calibrate_gyro(const std::vector<core::ImuSample>& at_rest);
  // The gyro bias taken off the samples now: the calibration's, plus what the flow found.
  const core::Vec3& gyro_bias_rad_s() const { return attitude_.gyro_bias_rad_s(); }
  // Sensor samples in time order, each before the frames that follow it.
  void add_imu(const core::ImuSample& sample);
  void add_sonar(const core::SonarReading& reading);
  // A downward frame (8-bit grey or BGR at the camera's size) taken at t_s. The first frame
  // (and one after reset()) only starts tracking: nullopt. Throws core::InputError for an
  // image of the wrong size or type, or a time not after the previous frame's.
  std::optional<FlowUpdate> add_frame(core::Seconds t_s, const cv::Mat& image);
  // Forgets the previous frame (the next one restarts tracking); keeps pose and velocity.
  void reset_tracking();

  // The filtered sonar height of the body above the ground, carried to t_s at its rate;
  // nullopt without a valid reading within max_sonar_age_s.
  std::optional<double> height_m(core::Seconds t_s) const;
  // Sonar readings refused as spikes (sonar_gate_m) since the start.
  long sonar_spikes() const { return sonar_spikes_; }
  // The gyro check (gyro_check_*): the flow's mean turn rate (rad/s, about the camera axis)
  // and whether it is beyond gyro_check_rad_s.
  double flow_turn_rate_rad_s() const { return flow_turn_rate_rad_s_; }
  bool gyro_disagrees() const {
    return opts_.gyro_check_rad_s > 0 && std::abs(flow_turn_rate_rad_s_) > opts_.gyro_check_rad_s;
  }
  const core::Pose& T_odom_body() const { return T_odom_body_; }
  const core::Vec3& v_odom_m_s() const { return v_odom_m_s_; }
  const FlowOdometryOptions& options() const { return opts_; }
  // The cell centres (OpenCV pixel coordinates, pixel centres at integers).
  const std::vector<cv::Point2f>& grid() const { return grid_; }
  // The features chosen in the last frame, tracked from into the next one (same coordinates).
  std::vector<cv::Point2f> features() const;

 private:
  // Step 6: the gyro bias about the camera axis from the inliers' de-rotated flow.
  void estimate_gyro_bias(const std::vector<cv::Point2f>& from, const std::vector<core::Vec2>& flow,
                          const std::vector<char>& inlier, const core::Mat3& R_bc);
  std::optional<double> camera_height_m(core::Seconds t_s, const core::Mat3& R_odom_body) const;
  void choose_features();

  const FlowOdometryOptions opts_;
  const core::PinholeCamera camera_;
  AttitudeFilter attitude_;
  std::vector<cv::Point2f> grid_;
  std::vector<cv::Rect> cells_;  // where features are chosen, on the ROI's pyramid level
  cv::Rect roi_;                 // the part of the image the pyramids are built on
  std::vector<cv::Mat> prev_pyramid_;
  std::vector<cv::Point2f> prev_features_;  // chosen in the previous frame, ROI coordinates
  bool has_prev_ = false;
  core::Seconds prev_t_s_ = 0;
  core::Mat3 prev_R_gyro_ = core::Mat3::Identity();
  core::Mat3 prev_R_odom_body_ = core::Mat3::Identity();
  std::optional<double> prev_height_m_;
  core::Vec2 prev_flow_px_ = core::Vec2::Zero();  // translational flow guess for the next frame
  bool has_range_ = false;                        // the last sonar reading was valid
  long sonar_spikes_ = 0;
  double flow_turn_rate_rad_s_ = 0;    // the gyro check's mean
  core::Seconds height_t_s_ = -1e300;  // time of the last valid reading
  double height_m_ = 0;                // filtered body height above the ground at height_t_s_
  double height_rate_m_s_ = 0;         // and its rate
  core::Pose T_odom_body_ = core::Pose::Identity();
  core::Vec3 v_odom_m_s_ = core::Vec3::Zero();
  bool has_pose_ = false;
  // The accelerometer between frames: velocity change since the last frame (odometry frame)
  // and the bias estimate (body frame).
  bool has_imu_ = false;
  core::Seconds imu_t_s_ = 0;
  core::Vec3 dv_since_frame_m_s_ = core::Vec3::Zero();
  core::Vec3 accel_bias_m_s2_ = core::Vec3::Zero();
  core::Vec3 calibrated_gyro_bias_rad_s_ = core::Vec3::Zero();  // calibrate_gyro()'s
  core::Seconds t_measured_s_ = -1e300;  // time of the last measured velocity
  core::Seconds t_first_s_ = 0;          // time of the first frame
  bool measured_last_ = false;           // the previous update measured
  bool carried_ = false;  // the velocity is measured or carried by the IMU (not decayed or unset)
  // Scratch, kept to avoid allocations per frame.
  cv::Mat grey_;
  cv::Mat flat_f_, flat_mean_;      // the flat field's frame as float and its local mean
  cv::Mat whole_prev_, whole_cur_;  // the whole-image alignment's smoothed frames ...
  core::Seconds whole_t_s_ = std::numeric_limits<double>::quiet_NaN();  // ... whole_cur_'s time
  cv::Mat response_;
  std::vector<std::pair<float, cv::Point2f>> best_;  // each cell's strongest response and pixel
  std::vector<cv::Mat> pyramid_;
  std::vector<cv::Point2f> next_pts_;
  std::vector<unsigned char> status_;
  std::vector<float> err_;
};

}  // namespace thicket::odometry
