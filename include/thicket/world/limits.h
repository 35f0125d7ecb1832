// The one range of each quantity of a forest, whichever way it comes in (stem map CSV, world
// file, PLY points, the generator): what the program writes, it reads back.
#pragma once

#include <string>

#include "thicket/world/generator.h"
#include "thicket/world/tree.h"

namespace thicket::world {

inline constexpr double kMaxCoordinateM = 1e7;  // |x|, |y| of a stem, |x|, |y|, |z| of a point
inline constexpr double kMaxDbhM = 10;          // diameter at breast height: (0, 10] m
inline constexpr double kMaxHeightM = 200;      // tree height: [0, 200] m (0: the allometry's)

// "" when every quantity of `s` is finite and in range, else what is wrong, e.g.
// "dbh_m = 50: must be in (0, 10] m".
std::string stem_range_error(const Stem& s);
// As stem_range_error, for a point of a point cloud.
std::string point_range_error(const Vec3& p_m);
// As stem_range_error, for an extent: finite, within kMaxCoordinateM, min <= max.
std::string extent_range_error(const Rect& r);

}  // namespace thicket::world
