// thicket library build: the receding-horizon trajectory library and its pictures
// (experiment/library_files.h).
#include <iomanip>
#include <sstream>

#include "commands.h"
#include "thicket/experiment/library_files.h"

namespace thicket::app {

void apply_library_args(core::ConfigSchema& schema, const Settings& s, const LibraryArgs& a) {
  if (!a.select.empty()) schema.set("planning.library.select=" + a.select, "--select");
  if (!a.length_m.empty()) schema.set("planning.library.length_m=" + a.length_m, "--length-m");
  if (a.candidates.empty()) return;
  const int values = experiment::turn_rate_values_for(a.candidates, s.library);
  schema.set("planning.library.turn_rate_values=" + std::to_string(values), "--candidates");
}

void cmd_library_build(const Settings& s, const Common& c) {
  const std::filesystem::path path = c.out.empty() ? "library.yml" : c.out;
  const experiment::LibraryFiles r = experiment::write_library_files(s.library, path);
  const std::string stem = path.stem().string();
  std::ostringstream line;
  line << std::setprecision(4) << "kept " << r.kept << " of " << r.candidates << " trajectories of "
       << s.library.length_m << " m; dispersion " << r.first_dispersion_m2 << " -> "
       << r.last_dispersion_m2 << " m^2; wrote " << (r.dir / path.filename()).string() << ", "
       << stem << ".png, " << stem << "_dispersion.csv";
  say(c, line.str());
}

}  // namespace thicket::app
