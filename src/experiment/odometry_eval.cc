#include "thicket/experiment/odometry_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "thicket/control/pure_pursuit.h"
#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/output.h"
#include "thicket/core/progress.h"
#include "thicket/core/statistics.h"
#include "thicket/odometry/flow_odometry.h"
#include "thicket/odometry/track_metrics.h"
#include "thicket/render/renderer.h"
#include "thicket/sim/eval_paths.h"
#include "thicket/sim/sensor_rig.h"
#include "thicket/world/forest.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

namespace {

// Top view of the true (red) and estimated (blue) tracks with a 1 m grid.
// The estimate's colour by the quality of the update that ended at each point.
cv::Scalar quality_colour(int quality) {
  switch (static_cast<odometry::Quality>(quality)) {
    case odometry::Quality::kOk:
      return cv::Scalar(220, 90, 30);  // blue
    case odometry::Quality::kWholeImage:
      return cv::Scalar(30, 150, 240);  // orange
    case odometry::Quality::kInertial:
      return cv::Scalar(180, 60, 160);  // purple
    default:
      return cv::Scalar(150, 150, 150);  // grey: decaying
  }
}

cv::Mat draw_tracks(const std::vector<core::Vec3>& truth, const std::vector<core::Vec3>& est,
                    const std::vector<int>& qualities, const std::string& title) {
  const int size = 800, margin = 50;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto* track : {&truth, &est}) {
    for (const auto& p : *track) {
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  }
  const double span = std::max({x1 - x0, y1 - y0, 1.0});
  const double scale = (size - 2 * margin) / span;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  auto px = [&](const core::Vec3& p) {
    return cv::Point(static_cast<int>(std::lround(0.5 * size + (p.x() - cx) * scale)),
                     static_cast<int>(std::lround(0.5 * size - (p.y() - cy) * scale)));
  };
  cv::Mat img(size, size, CV_8UC3, cv::Scalar(255, 255, 255));
  const double half = 0.5 * size / scale;
  for (double g = std::floor(cx - half); g <= cx + half; g += 1.0) {
    const int u = px({g, cy, 0}).x;
    cv::line(img, {u, 0}, {u, size - 1}, cv::Scalar(225, 225, 225), 1);
  }
  for (double g = std::floor(cy - half); g <= cy + half; g += 1.0) {
    const int v = px({cx, g, 0}).y;
    cv::line(img, {0, v}, {size - 1, v}, cv::Scalar(225, 225, 225), 1);
  }
  auto polyline = [&](const std::vector<core::Vec3>& track, const cv::Scalar& colour) {
    std::vector<cv::Point> pts;
    pts.reserve(track.size());
    for (const auto& p : track) pts.push_back(px(p));
    cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
  };
  polyline(truth, cv::Scalar(40, 40, 220));
  for (std::size_t i = 1; i < est.size(); ++i) {
    cv::line(img, px(est[i - 1]), px(est[i]), quality_colour(qualities[i] < 0 ? 0 : qualities[i]),
             2, cv::LINE_AA);
  }
  if (!truth.empty()) cv::circle(img, px(truth.front()), 6, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(img, title, {12, 24}, font, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img,
              "red: truth   flow odometry: blue features, orange whole image, purple IMU, grey "
              "decaying   grid: 1 m   o: start",
              {12, size - 14}, font, 0.4, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  return img;
}

}  // namespace

nlohmann::json metrics_json(const OdometryEvalResult& r, const OdometryEvalArgs& a,
                            std::uint64_t seed) {
  nlohmann::json qj;
  for (int q = 0; q < odometry::kQualityCount; ++q) {
    qj[odometry::to_string(static_cast<odometry::Quality>(q))] =
        r.quality_counts[static_cast<std::size_t>(q)];
  }
  const auto& m = r.metrics;
  // No 3 s window in a shorter run: no RPE, rather than a perfect 0.
  const nlohmann::json rpe = m.rpe_windows > 0 ? nlohmann::json(m.rpe_pct) : nlohmann::json();
  return {{"rpe_3s_pct", rpe},
          {"drift_pct", m.drift_pct},
          {"velocity_rmse_mps", m.velocity_rmse_m_s},
          {"updates_rejected_pct", r.updates_rejected_pct},
          {"features_ok_pct", r.features_ok_pct},
          {"measured_pct", r.measured_pct},
          {"whole_image_pct", r.whole_image_pct},
          {"whole_image_ms_p50", r.whole_image_ms_p50},
          {"longest_unmeasured_s", r.longest_unmeasured_s},
          {"update_ms_p50", r.update_ms_p50},
          {"update_ms_p95", r.update_ms_p95},
          {"rpe_windows", m.rpe_windows},
          {"path_length_m", m.path_length_m},
          {"updates", r.updates},
          {"quality_counts", qj},
          {"max_body_rate_deg_s", r.max_body_rate_deg_s},
          {"gyro_bias_left_deg_s", r.gyro_bias_left_deg_s},
          {"path", a.path},
          {"ground", a.ground},
          {"gsd_m", a.ground == "procedural" ? 0.0 : a.gsd_m},
          {"speed_m_s", a.speed_m_s},
          {"seconds", a.seconds},
          {"rate_hz", a.rate_hz},
          {"derotation", r.derotation},
          {"seed", seed}};
}

namespace {

// The rig's samples into the odometry; the last frame's update and its wall time.
struct OdometrySink : sim::SensorSink {
  explicit OdometrySink(odometry::FlowOdometry& o) : odo(o) {}
  void add_imu(const core::ImuSample& m) override { odo.add_imu(m); }
  void add_range(const core::SonarReading& m) override { odo.add_sonar(m); }
  void add_down_frame(const core::CameraFrame& f) override {
    const auto start = std::chrono::steady_clock::now();
    last = odo.add_frame(f.t_s, f.image);
    last_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ++frames;
  }
  odometry::FlowOdometry& odo;
  std::optional<odometry::FlowUpdate> last;
  double last_ms = 0;
  int frames = 0;
};

}  // namespace

OdometryEvalResult evaluate_odometry(const Settings& s, const OdometryEvalArgs& a,
                                     std::uint64_t seed, const fs::path& out_dir,
                                     const std::function<void(const std::string&)>& say,
                                     bool progress) {
  // Every argument is checked before any work.
  const sim::EvalPathKind kind = sim::parse_eval_path_kind(a.path);
  if (!(a.rate_hz > 0) || a.rate_hz > 1000) {
    throw core::InputError("--rate-hz " + std::to_string(a.rate_hz) + ": must be in (0, 1000]");
  }
  if (!(a.seconds > 0) || a.seconds > 3600) {
    throw core::InputError("--seconds " + std::to_string(a.seconds) + ": must be in (0, 3600]");
  }
  if (a.seconds * a.rate_hz < 1) {
    throw core::InputError("--seconds " + std::to_string(a.seconds) + " at --rate-hz " +
                           std::to_string(a.rate_hz) + ": fewer than two frames; nothing to track");
  }
  // The speed and the ground's scale meet the rules of their configuration keys.
  const auto checked = [](const char* flag, const auto& opts, const char* prefix) {
    try {
      core::validate(opts, prefix);
    } catch (const core::ConfigError& e) {
      throw core::InputError(std::string(flag) + ": " + e.what());
    }
  };
  control::PurePursuitOptions speed = s.stack.pursuit;
  speed.max_speed_m_s = a.speed_m_s;
  checked("--speed", speed, "control.pursuit");
  render::RenderOptions ropts = s.render;
  ropts.ground_image_gsd_m = a.gsd_m;
  checked("--gsd-m", ropts, "render");
  if (a.ground != "procedural") {
    if (!fs::is_regular_file(a.ground)) {
      throw core::InputError("--ground " + a.ground + ": no such image file (or say procedural)");
    }
    ropts.ground_image = a.ground;
  }
  const sim::EvalPath path(kind, a.speed_m_s, s.odometry_eval);
  // Refused here, before any work, when it is a folder that holds something else.
  core::StagedFolder out(out_dir, "metrics.json");

  const world::Forest forest({}, world::Ground(s.ground, seed));
  const core::PinholeCamera camera(s.down_camera);
  odometry::FlowOdometryOptions fopts = s.stack.odometry;
  if (a.no_derotation) fopts.derotate = false;
  odometry::FlowOdometry odo(fopts, camera);
  // The closed loop's sensors (sim::SensorRig: IMU, sonar, the downward camera at --rate-hz),
  // straight into the odometry.
  sim::SensorRigOptions rig_opts = s.sensor_rig;
  rig_opts.camera_rate_hz = a.rate_hz;
  sim::SensorRig rig(rig_opts, ropts, camera, s.imu, s.sonar, true, seed);  // reads the ground
  OdometrySink sink(odo);

  // At rest before the start (on a stand, level, at the start position): the gyro bias is
  // calibrated from these samples, as an autopilot does at boot.
  core::Vec3 gyro_bias_estimate = core::Vec3::Zero();
  if (const auto at_rest = rig.at_rest(path.state(0).T_world_body); !at_rest.empty()) {
    gyro_bias_estimate = odo.calibrate_gyro(at_rest);
  }

  const auto frames = static_cast<long>(std::floor(a.seconds * a.rate_hz)) + 1;
  std::vector<odometry::TrackPoint> track;
  std::vector<double> update_ms;
  std::array<long, odometry::kQualityCount> quality_counts{};
  std::vector<int> qualities;
  std::vector<double> whole_image_ms;
  double longest_unmeasured_s = 0;
  if (say)
    say("rendering " + std::to_string(frames) + " downward frames along the " + a.path + " path (" +
        std::to_string(a.seconds) + " s at " + std::to_string(a.rate_hz) + " Hz)");
  core::Progress bar("odometry (frames)", static_cast<std::size_t>(frames), progress);
  for (long i = 0; i < frames; ++i, bar.advance()) {
    const double t = static_cast<double>(i) / a.rate_hz;
    sink.frames = 0;
    rig.advance(
        forest, [&](double ts) { return path.state(ts); }, t, sink);
    if (sink.frames != 1) throw std::logic_error("odometry eval: one frame per step expected");
    const sim::VehicleState truth = path.state(t);
    odometry::TrackPoint p;
    p.t_s = t;
    p.T_world_body = truth.T_world_body;
    p.v_world_m_s = truth.v_world_m_s;
    p.T_odom_body = odo.T_odom_body();
    p.v_odom_m_s = odo.v_odom_m_s();
    if (const auto& u = sink.last) {
      update_ms.push_back(sink.last_ms);
      ++quality_counts[static_cast<std::size_t>(u->quality)];
      if (u->whole_image_ms > 0) whole_image_ms.push_back(u->whole_image_ms);
      longest_unmeasured_s = std::max(longest_unmeasured_s, u->since_measured_s);
      qualities.push_back(static_cast<int>(u->quality));
    } else {
      qualities.push_back(-1);
    }
    track.push_back(p);
  }

  const odometry::TrackMetrics m = odometry::evaluate_track(track, 3.0);
  // What is left of the gyro bias at the end (the calibration's error plus the bias walk).
  const double gyro_bias_error =
      core::rad_to_deg((gyro_bias_estimate - rig.imu().gyro_bias_rad_s()).norm());
  const long updates = static_cast<long>(update_ms.size());
  const long rejected = updates - quality_counts[static_cast<std::size_t>(odometry::Quality::kOk)] -
                        quality_counts[static_cast<std::size_t>(odometry::Quality::kWholeImage)];
  OdometryEvalResult r;
  r.metrics = m;
  r.updates = updates;
  r.updates_rejected_pct = updates > 0 ? 100.0 * static_cast<double>(rejected) / updates : 0.0;
  r.update_ms_p50 = core::quantile(update_ms, 0.5);
  r.update_ms_p95 = core::quantile(update_ms, 0.95);
  r.quality_counts = quality_counts;
  auto pct = [&](double n) { return updates > 0 ? 100.0 * n / static_cast<double>(updates) : 0.0; };
  r.features_ok_pct = pct(static_cast<double>(quality_counts[0]));
  r.measured_pct = pct(static_cast<double>(updates - rejected));
  r.whole_image_pct = pct(static_cast<double>(whole_image_ms.size()));
  r.whole_image_ms_p50 = core::quantile(whole_image_ms, 0.5);
  r.longest_unmeasured_s = longest_unmeasured_s;
  r.max_body_rate_deg_s = core::rad_to_deg(path.max_rate_rad_s(a.seconds));
  r.gyro_bias_left_deg_s = gyro_bias_error;
  r.derotation = fopts.derotate;
  const nlohmann::json j = metrics_json(r, a, seed);

  { out.write("metrics.json", j.dump(2) + "\n"); }
  const std::vector<core::Vec3> est = odometry::aligned_estimate(track);
  {
    std::ostringstream file;
    file << "t_s,true_x_m,true_y_m,true_z_m,est_x_m,est_y_m,est_z_m,quality\n";
    file << std::setprecision(6) << std::fixed;
    for (std::size_t i = 0; i < track.size(); ++i) {
      const core::Vec3 p = track[i].T_world_body.translation();
      file << track[i].t_s << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << est[i].x()
           << ',' << est[i].y() << ',' << est[i].z() << ','
           << (qualities[i] < 0 ? "start"
                                : odometry::to_string(static_cast<odometry::Quality>(qualities[i])))
           << '\n';
    }
    out.write("track.csv", file.str());
  }
  std::vector<core::Vec3> truth;
  truth.reserve(track.size());
  for (const auto& p : track) truth.push_back(p.T_world_body.translation());
  std::ostringstream title;
  title << a.path << " " << std::fixed << std::setprecision(1) << a.speed_m_s << " m/s, "
        << a.seconds << " s at " << a.rate_hz << " Hz" << (fopts.derotate ? "" : ", no de-rotation")
        << ": RPE(3 s) " << std::setprecision(2);
  if (m.rpe_windows > 0) {
    title << m.rpe_pct << " %";
  } else {
    title << "none (under 3 s)";
  }
  title << ", drift " << m.drift_pct << " %";
  core::write_image(out.stage("tracks.png").string(),
                    draw_tracks(truth, est, qualities, title.str()));
  out.commit();

  return r;
}

}  // namespace thicket::experiment
