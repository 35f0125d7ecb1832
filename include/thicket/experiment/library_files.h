// `thicket library build`'s files: the receding-horizon trajectory library (planning.library.*,
// Dey, Shankar, Zeng et al., sec. "Planning and Control": candidates of the model, maximum-
// dispersion selection), an overhead PNG of the fan and the dispersion after each pick.
#pragma once

#include <filesystem>
#include <string>

#include "thicket/planning/trajectory_library.h"

namespace thicket::experiment {

// The planning.library.turn_rate_values that make `candidates` (as the user typed it) the
// number of candidates: turn_rate_values^segments (times climb_rate_values when three_d).
// Throws core::InputError naming --candidates when it is not such a count.
int turn_rate_values_for(const std::string& candidates,
                         const planning::TrajectoryLibraryOptions& o);

struct LibraryFiles {
  std::size_t kept = 0, candidates = 0;
  double first_dispersion_m2 = 0, last_dispersion_m2 = 0;
  std::filesystem::path dir;  // where the files were written
};

// Builds the library of `o` into `path` (YAML), <stem>.png and <stem>_dispersion.csv beside
// it, all written together or none. Throws core::InputError when `path` names no file.
LibraryFiles write_library_files(const planning::TrajectoryLibraryOptions& o,
                                 const std::filesystem::path& path);

}  // namespace thicket::experiment
