// The subcommands of `thicket`. Each takes the resolved settings and its own arguments,
// writes its outputs atomically and throws core::InputError on bad input.
#pragma once

#include <cstdint>
#include <string>

#include "episode.h"
#include "settings.h"

namespace thicket::app {

struct Common {
  std::string config_path;        // --config FILE.yml
  std::vector<std::string> sets;  // --set key=value
  std::uint64_t seed = 1;         // --seed N
  std::string out;                // --out PATH
  bool quiet = false;             // --quiet
};

struct WorldArgs {
  std::string world_path;     // --world FILE.yml
  std::string stem_map_path;  // --stem-map FILE.csv
};

void say(const Common& c, const std::string& line);

void cmd_world_generate(const Settings& s, const Common& c, const std::string& extent);
void cmd_world_import(const Settings& s, const Common& c, const std::string& stem_map);
void cmd_world_show(const Settings& s, const Common& c, const WorldArgs& w, double px_per_m);
void cmd_render(const Settings& s, const Common& c, const WorldArgs& w, const std::string& camera,
                const std::string& pose, const std::string& illumination, bool stereo);
void cmd_demo(const Settings& s, const Common& c);

struct StereoArgs {
  std::string left, right, calib;  // --left L.png --right R.png --calib calib.txt
};
// disparity.pfm, depth.pfm and depth.png of a rectified pair into the folder c.out.
void cmd_stereo(const Settings& s, const Common& c, const StereoArgs& a);
// {bad_2_pct, avg_err_px, density} of a disparity against ground truth into the file c.out.
void cmd_stereo_eval(const Common& c, const std::string& disparity_path,
                     const std::string& gt_path);

struct FlowEvalArgs {
  std::string prev, next, gt, invalid;  // --prev --next --gt F.flo [--invalid M.png]
  std::string method;                   // --method farneback|dis ("": perception.flow.method)
};
// {epe_px, time_ms} of the dense flow of a grey pair against .flo ground truth into c.out.
void cmd_flow_eval(const Settings& s, const Common& c, const FlowEvalArgs& a);

struct OdometryEvalArgs {
  std::string ground = "procedural";  // --ground procedural|IMAGE
  double gsd_m = 0.1;                 // --gsd-m: metres per pixel of IMAGE
  std::string path = "figure8";       // --path figure8|walk|line
  double speed_m_s = 2.0;             // --speed
  double seconds = 20.0;              // --seconds
  double rate_hz = 120.0;             // --rate-hz: downward camera frame rate
  bool no_derotation = false;         // --no-derotation
};
// The flow odometry along a known path over rendered ground, scored against the truth, into
// the folder c.out: metrics.json, track.csv, tracks.png.
void cmd_odometry_eval(const Settings& s, const Common& c, const OdometryEvalArgs& a);

struct LibraryArgs {
  std::string candidates, select, length_m;  // --candidates --select --length-m ("": config)
};
// Writes the options of `a` into `schema` (before validation); --candidates sets
// planning.library.turn_rate_values. core::InputError when the count is not a power.
void apply_library_args(core::ConfigSchema& schema, const Settings& s, const LibraryArgs& a);
// The trajectory library into the file c.out (default library.yml), with <stem>.png and
// <stem>_dispersion.csv beside it.
void cmd_library_build(const Settings& s, const Common& c);

// A closed-loop episode (apps/episode.h) into the folder c.out, seeded by c.seed, OpenCV
// single-threaded (the realtime factor is one core's).
void cmd_fly(const Settings& s, const Common& c, EpisodeSpec spec);

struct ExperimentArgs {
  std::string plan;       // --plan FILE.yml (config/experiments/)
  int jobs = 2;           // --jobs N: episodes flown at once, one thread each
  bool no_plots = false;  // --no-plots
};
// Every (condition, seed) of a plan into c.out/runs/<condition>/seed-<n>/ (those already there
// are kept: resumable), then results.csv, results.json, table.md and the plots.
void cmd_experiment(const Settings& s, const Common& c, const ExperimentArgs& a);

// Frame pairs, labels and cached features of `frames` training flights into the folder c.out.
void cmd_dataset_generate(const Settings& s, const Common& c, int frames,
                          const std::string& labels);
// A depth model (model.yml) from a data set; regressor "" takes perception.depth.regressor.kind.
void cmd_depth_train(const Settings& s, const Common& c, const std::string& data,
                     const std::string& regressor, const std::string& groups);
// metrics.json of a model on a data set's ground-truth labels.
void cmd_depth_eval(const Settings& s, const Common& c, const std::string& model,
                    const std::string& data);
// The three depth maps and an overlay of one frame pair into the folder c.out.
// model: a model file, or a selection folder (features select) whose longest prefix within
// budget_ms is used; budget_ms < 0 takes perception.depth.budget_ms (0: every group).
void cmd_depth_predict(const Settings& s, const Common& c, const std::string& model,
                       const std::string& prev, const std::string& image, double budget_ms = -1);

// Shared by depth train and features select (cmd_depth.cc): rows of `x` (and their labels)
// whose label is finite and positive, split into those of held-out frames and the rest.
struct Split {
  perception::RowMatrixXf x_train, x_val;
  Eigen::VectorXf y_train, y_val;
};
Split split_rows(const cv::Mat& x, const cv::Mat& y, int patches,
                 const std::vector<bool>& held_out_frame);
// The layout of `names` (in that order) with the dims of the set's groups.
perception::FeatureLayout layout_of(const DatasetManifest& m,
                                    const std::vector<std::string>& names);
// The frames held out for early stopping, the LUT and held-out errors: the last tenth of the
// forests (the last tenth of the frames in a one-forest set).
std::vector<bool> held_out_frames(const DatasetManifest& m);

// Each feature group's median time per frame (one thread, frames x repeats runs over the
// set's own images) into c.out (default DIR/costs.json), printed as a table.
void cmd_features_time(const Settings& s, const Common& c, const std::string& data, int frames,
                       int repeats);
// The greedy anytime order of the set's groups (method omp or fr), a model per prefix and the
// comparison with the best subset per budget into the folder c.out; costs "" is DIR/costs.json.
void cmd_features_select(const Settings& s, const Common& c, const std::string& data,
                         const std::string& method, const std::string& costs);
// The prefix of a selection folder that `depth predict --budget-ms` uses: the longest within
// budget_ms (<= 0: all). core::InputError when the budget is below the first group's cost.
struct PrefixChoice {
  std::string model_path;
  int prefix = 0;
  double cumulative_ms = 0.0;
  std::vector<std::string> groups;
};
PrefixChoice choose_prefix(const std::string& selection_dir, double budget_ms);

// "WxH" in metres, e.g. "200x100".
std::pair<double, double> parse_extent(const std::string& text);
// "x,y,z,yaw_deg,pitch_deg,roll_deg" as a pose.
core::Pose parse_pose(const std::string& text);

}  // namespace thicket::app
