#include "thicket/world/limits.h"

#include <cmath>
#include <sstream>

namespace thicket::world {
namespace {

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string coordinate_error(const char* name, double v) {
  if (std::isfinite(v) && std::abs(v) <= kMaxCoordinateM) return "";
  return std::string(name) + " = " + number(v) + ": must be finite and in [-1e7, 1e7] m";
}

}  // namespace

std::string stem_range_error(const Stem& s) {
  for (auto e : {coordinate_error("x_m", s.xy_m.x()), coordinate_error("y_m", s.xy_m.y())}) {
    if (!e.empty()) return e;
  }
  if (!(s.dbh_m > 0 && s.dbh_m <= kMaxDbhM)) {
    return "dbh_m = " + number(s.dbh_m) + ": must be in (0, " + number(kMaxDbhM) + "] m";
  }
  if (!(s.height_m >= 0 && s.height_m <= kMaxHeightM)) {
    return "height_m = " + number(s.height_m) + ": must be in [0, " + number(kMaxHeightM) +
           "] m (0: from the allometry)";
  }
  return "";
}

std::string point_range_error(const Vec3& p_m) {
  for (auto e : {coordinate_error("x", p_m.x()), coordinate_error("y", p_m.y()),
                 coordinate_error("z", p_m.z())}) {
    if (!e.empty()) return e;
  }
  return "";
}

std::string extent_range_error(const Rect& r) {
  for (auto e : {coordinate_error("min_x", r.min_x), coordinate_error("min_y", r.min_y),
                 coordinate_error("max_x", r.max_x), coordinate_error("max_y", r.max_y)}) {
    if (!e.empty()) return "extent_m " + e;
  }
  if (!(r.min_x <= r.max_x && r.min_y <= r.max_y)) {
    return "extent_m [" + number(r.min_x) + ", " + number(r.min_y) + ", " + number(r.max_x) + ", " +
           number(r.max_y) + "]: must be [min_x, min_y, max_x, max_y] with min <= max";
  }
  return "";
}

}  // namespace thicket::world
