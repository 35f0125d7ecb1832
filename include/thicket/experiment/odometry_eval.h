// `thicket odometry eval`: the downward camera moved along a known path (flown or carried by
// hand) over procedural ground or an external ground image; frames rendered, the simulated
// gyro and sonar sampled at their rates, the flow odometry run on them, and its relative pose
// scored against the truth (Dey, Shankar, Zeng et al., sec. "Pose Estimation": the tracker
// against motion capture).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "thicket/experiment/settings.h"
#include "thicket/odometry/flow_odometry.h"
#include "thicket/odometry/track_metrics.h"

namespace thicket::experiment {

struct OdometryEvalArgs {
  std::string ground = "procedural";  // procedural, or a ground image file
  double gsd_m = 0.1;                 // metres per pixel of the ground image
  std::string path = "figure8";       // figure8|walk|line (sim/eval_paths.h)
  double speed_m_s = 2.0;             // speed along the path
  double seconds = 20.0;              // duration of the path
  double rate_hz = 120.0;             // downward camera frame rate
  bool no_derotation = false;         // odometry.flow.derotate off
};

struct OdometryEvalResult {
  odometry::TrackMetrics metrics;     // relative pose error, drift, velocity error
  long updates = 0;                   // flow updates (frames after the first)
  double updates_rejected_pct = 0.0;  // updates of a quality other than ok
  double update_ms_p50 = 0.0;         // wall time of one update, median
  double update_ms_p95 = 0.0;         // and 95th percentile
  std::array<long, odometry::kQualityCount> quality_counts{};  // per odometry::Quality
  double features_ok_pct = 0.0;       // updates measured by the features (quality ok)
  double measured_pct = 0.0;          // updates measured at all (ok or whole_image)
  double whole_image_pct = 0.0;       // updates that tried the whole-image alignment
  double whole_image_ms_p50 = 0.0;    // its cost when tried, median
  double longest_unmeasured_s = 0.0;  // longest stretch without a measurement
  double max_body_rate_deg_s = 0.0;   // of the path
  double gyro_bias_left_deg_s = 0.0;  // gyro bias error at the end
  bool derotation = true;             // whether the gyro de-rotated the flow
};

// Runs the evaluation, seeded by `seed`, and writes into `out_dir` (atomically) metrics.json,
// track.csv and tracks.png. core::InputError on bad arguments or a missing ground image.
// `say` gets a line at the start; `progress` draws a bar of the frames on stderr.
OdometryEvalResult evaluate_odometry(const Settings& s, const OdometryEvalArgs& a,
                                     std::uint64_t seed, const std::filesystem::path& out_dir,
                                     const std::function<void(const std::string&)>& say = {},
                                     bool progress = false);

// metrics.json of a result.
nlohmann::json metrics_json(const OdometryEvalResult& r, const OdometryEvalArgs& a,
                            std::uint64_t seed);

}  // namespace thicket::experiment
