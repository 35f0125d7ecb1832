// thicket fly: one closed-loop episode (apps/episode.h) with its outputs in --out.
#include <iomanip>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "commands.h"
#include "thicket/core/progress.h"

namespace thicket::app {
namespace fs = std::filesystem;

void cmd_fly(const Settings& s, const Common& c, EpisodeSpec spec) {
  spec.seed = c.seed;
  const EpisodeSpec e = resolve_spec(spec);
  cv::setNumThreads(0);  // one core: the realtime factor is the single-threaded one
  const fs::path dir = c.out.empty() ? fs::path("flight") : fs::path(c.out);
  std::ostringstream head;
  head << "flying " << (e.scenario.empty() ? "" : e.scenario + ": ") << e.vehicle << ", "
       << e.perception << (e.perception == "monocular" ? " (" + e.predictions + ")" : "")
       << ", pose " << e.pose;
  say(c, head.str());
  std::unique_ptr<core::Progress> bar;  // metres flown
  const auto outcome = run_episode(s, e, dir, [&](double flown_m, double total_m) {
    if (!bar) bar = std::make_unique<core::Progress>("fly (m)", std::size_t(total_m), !c.quiet);
    const auto m = static_cast<std::size_t>(std::min(flown_m, total_m));
    if (m > bar->done()) bar->advance(m - bar->done());
  });
  bar.reset();
  const auto& j = outcome.summary;
  std::ostringstream line;
  line << std::fixed << std::setprecision(1) << j["distance_m"].get<double>() << " m, "
       << j["interventions"].get<int>() << " interventions (mean "
       << j["mean_distance_between_interventions_m"].get<double>() << " m between), "
       << j["trees_encountered"].get<int>() << " trees encountered, " << std::setprecision(2)
       << j["trees_avoided_pct"].get<double>() << " % avoided ("
       << j["large_trees_avoided_pct"].get<double>() << " % large, "
       << j["small_trees_avoided_pct"].get<double>() << " % small); replan p50 "
       << std::setprecision(3) << j["replan_ms_p50"].get<double>() << " ms, perception p50 "
       << std::setprecision(1) << j["perception_ms_p50"].get<double>() << " ms, realtime x"
       << j["realtime_factor"].get<double>();
  say(c, line.str());
  std::string files;
  for (const auto& f : outcome.files) files += (files.empty() ? "" : ",") + f;
  say(c, "wrote " + dir.string() + "/{" + files + "}");
}

}  // namespace thicket::app
