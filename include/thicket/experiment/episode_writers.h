// The files of an episode's folder (docs/cli.md, thicket fly): summary.json from the
// EpisodeSummary, trajectory.csv (true and estimated pose per control step), events.csv
// (replans and interventions in time order) and the pictures (overhead.png, snapshot.png,
// depth_examples.png; thicket/experiment/flight_pictures.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "thicket/experiment/episode.h"
#include "thicket/experiment/episode_forest.h"

namespace thicket::experiment {

void write_summary(const std::filesystem::path& path, const EpisodeSummary& summary);
void write_trajectory(const std::filesystem::path& path, const sim::FlightResult& result);
void write_events(const std::filesystem::path& path, const sim::FlightResult& result);

// Every file of the episode into `dir` (an existing folder); returns their names in order.
std::vector<std::string> write_episode(const std::filesystem::path& dir, const Settings& s,
                                       const EpisodeSpec& spec, EpisodeForest& forest,
                                       const EpisodeFlight& flight, const EpisodeSummary& summary);

}  // namespace thicket::experiment
