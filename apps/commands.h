// The subcommands of `thicket`. Each takes the resolved settings and its own arguments,
// writes its outputs atomically and throws core::InputError on bad input.
#pragma once

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "thicket/core/output.h"
#include "thicket/experiment/episode.h"
#include "thicket/experiment/odometry_eval.h"
#include "thicket/experiment/settings.h"

namespace thicket::app {

// v with `digits` decimals, for the tables the commands print.
inline std::string fmt(double v, int digits = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

using experiment::EpisodeSpec;
using experiment::OdometryEvalArgs;
using experiment::Settings;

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

using core::NamedInput;
using core::refuse_output_over_inputs;

void cmd_world_generate(const Settings& s, const Common& c, const std::string& extent);
void cmd_world_import(const Settings& s, const Common& c, const std::string& stem_map);
void cmd_world_show(const Settings& s, const Common& c, const WorldArgs& w, double px_per_m);
void cmd_render(const Settings& s, const Common& c, const WorldArgs& w, const std::string& camera,
                const std::string& pose, bool stereo);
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

// The modes and paths of `thicket fly` as given (its numbers are configuration keys).
struct FlyArgs {
  std::string scenario;                        // --scenario ("": none)
  std::string perception = "known-obstacles";  // --perception
  std::string predictions;                     // --predictions ("": the perception's default)
  std::string pose = "groundtruth";            // --pose
  std::string vehicle = "quadrotor";           // --vehicle
  std::string world_path, stem_map_path, virtual_obstacles_path, model_path;
  bool ros = false;                // --ros: the stack is a thicket_flight_node reached over ROS
  std::string bag_path;            // --bag FILE.bag: record the flight
  int threads = 1;                 // --threads N: OpenCV threads (rendering bands, feature groups)
  std::vector<std::string> given;  // the mode flags given on the command line ("--pose", ...)
};
// A closed-loop episode (thicket/experiment/episode.h) into the folder c.out, seeded by
// c.seed, on a.threads threads (1: OpenCV single-threaded, the realtime factor one core's).
void cmd_fly(const Settings& s, const Common& c, const FlyArgs& a);

struct ExperimentArgs {
  std::string plan;       // --plan FILE.yml (config/experiments/)
  int jobs = 2;           // --jobs N: episodes flown at once, one thread each
  bool no_plots = false;  // --no-plots
  std::string shard;      // --shard K/N: fly only shard K of N (thicket/experiment/shards.h)
  bool merge = false;     // --merge: gather every run (of --out and --from) and write tables
  std::vector<std::string> from;  // --from DIR...: shard folders merged into --out
  bool list = false;              // --list: print the runs (of --shard), not in --out
  int seeds = 0;                  // --seeds N: seeds 1..N instead of the plan's (0: the plan's)
};
// Every (condition, seed) of a plan (or of its shard) into c.out/runs/<condition>/seed-<n>/
// (those already there are kept: resumable), then results.csv, results.json, table.md and the
// plots; --merge writes those from the runs of several shards, --list prints the runs.
void cmd_experiment(const Settings& s, const Common& c, const ExperimentArgs& a);

// Frame pairs, labels and cached features of `frames` training flights into the folder c.out.
void cmd_dataset_generate(const Settings& s, const Common& c, int frames, const std::string& labels,
                          const std::string& groups);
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

// Each feature group's median time per frame (one thread, frames x repeats runs over the
// set's own images) into c.out (default DIR/costs.json), printed as a table.
void cmd_features_time(const Settings& s, const Common& c, const std::string& data, int frames,
                       int repeats);
// The greedy anytime order of the set's groups (method omp or fr), a model per prefix and the
// comparison with the best subset per budget into the folder c.out; costs "" is DIR/costs.json.
void cmd_features_select(const Settings& s, const Common& c, const std::string& data,
                         const std::string& method, const std::string& costs);
// "--seed N": a whole number in [0, 2^64), else core::InputError stating the range.
std::uint64_t parse_seed(const std::string& text);
// "WxH" in metres, e.g. "200x100".
std::pair<double, double> parse_extent(const std::string& text);
// "x,y,z,yaw_deg,pitch_deg,roll_deg" as a pose.
core::Pose parse_pose(const std::string& text);

}  // namespace thicket::app
