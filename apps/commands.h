// The subcommands of `thicket`. Each takes the resolved settings and its own arguments,
// writes its outputs atomically and throws core::InputError on bad input.
#pragma once

#include <cstdint>
#include <string>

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
void cmd_depth_predict(const Settings& s, const Common& c, const std::string& model,
                       const std::string& prev, const std::string& image);

// "WxH" in metres, e.g. "200x100".
std::pair<double, double> parse_extent(const std::string& text);
// "x,y,z,yaw_deg,pitch_deg,roll_deg" as a pose.
core::Pose parse_pose(const std::string& text);

}  // namespace thicket::app
