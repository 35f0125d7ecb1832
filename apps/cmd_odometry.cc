// thicket odometry eval (thicket/experiment/odometry_eval.h): runs it and prints its line.
#include <iomanip>
#include <sstream>

#include "commands.h"
#include "thicket/experiment/odometry_eval.h"

namespace thicket::app {

void cmd_odometry_eval(const Settings& s, const Common& c, const OdometryEvalArgs& a) {
  const std::filesystem::path out_dir = c.out.empty() ? "odometry" : c.out;
  refuse_output_over_inputs(out_dir.string(), {{"--ground", a.ground}});
  const auto r = experiment::evaluate_odometry(
      s, a, c.seed, out_dir, [&](const std::string& line) { say(c, line); }, !c.quiet);
  const auto& m = r.metrics;
  std::ostringstream line;
  line << std::fixed << std::setprecision(2) << "rpe_3s "
       << (m.rpe_windows > 0 ? fmt(m.rpe_pct, 2) + " %" : std::string("none (under 3 s)"))
       << ", drift " << m.drift_pct << " % of " << m.path_length_m << " m, velocity rmse "
       << std::setprecision(3) << m.velocity_rmse_m_s << " m/s, measured " << std::setprecision(1)
       << r.measured_pct << " % (features " << r.features_ok_pct << " %, whole image "
       << r.whole_image_pct << " %), longest gap " << std::setprecision(2) << r.longest_unmeasured_s
       << " s, update " << std::setprecision(3) << r.update_ms_p50 << " ms (p50); wrote "
       << out_dir.string() << "/{metrics.json,track.csv,tracks.png}";
  say(c, line.str());
}

}  // namespace thicket::app
