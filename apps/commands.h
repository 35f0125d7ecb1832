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

// "WxH" in metres, e.g. "200x100".
std::pair<double, double> parse_extent(const std::string& text);
// "x,y,z,yaw_deg,pitch_deg,roll_deg" as a pose.
core::Pose parse_pose(const std::string& text);

}  // namespace thicket::app
