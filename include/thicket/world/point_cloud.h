// Point clouds as virtual obstacles: the hardware-in-the-loop validation of Dey, Shankar, Zeng
// et al. (sec. "Validation of Modules") flies the vehicle in free space while the planner is fed
// a virtual point cloud. Clouds are read from PLY files (Turk, "The PLY polygon file format",
// 1994: ascii or binary_little_endian, a vertex element with float or double x, y, z; other
// elements and properties are skipped) and turned into a Forest of point obstacles.
//
// A point obstacle is a short vertical cylinder (radius radius_m, 2 * radius_m tall, centred on
// the point): one Tree per kept point, whose trunk is that cylinder, so ray casts, sphere
// collisions and nearest distances are exact against these solids and use the Forest's grid
// (cell cell_m). Points in one column_m x column_m column of the ground plane share a stem id:
// the column is one obstacle for encounters, interventions and failure classes, and each of its
// trees carries the column's width (the diameter about its centroid that covers its cylinders)
// as dbh_m. Points in one merge_m cube are one (the first in file order is kept), which bounds
// the primitives per cell of a dense scan; the surface then moves by at most merge_m * sqrt(3).
// Points lower than min_z_m are ground and are dropped.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "thicket/world/forest.h"
#include "thicket/world/generator.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::world {

struct PointCloud {
  std::vector<Vec3> points;  // world frame (x forward, y left, z up), metres
};

enum class PlyFormat { kAscii, kBinaryLittleEndian };

// Reads the vertices of a PLY file; throws core::InputError naming the file and what is wrong
// (not a PLY header, a format other than ascii or binary_little_endian, no vertex element or
// no float or double x, y, z, an unknown property type, truncated or unreadable data).
PointCloud read_ply_points(const std::string& path);
// As read_ply_points, from the file's bytes; `source` names it in messages.
PointCloud parse_ply_points(const std::string& bytes, const std::string& source);
// Writes points as a PLY file with float x, y, z (double with `doubles`). The caller stages
// `path` for atomicity; throws core::InputError when it cannot be written.
void write_ply_points(const std::string& path, const std::vector<Vec3>& points, PlyFormat format,
                      bool doubles = false);

struct PointObstacleOptions {
  double radius_m = 0.05;  // each point is a vertical cylinder of this radius, 2x as tall
  double merge_m = 0.05;   // points in one cube of this side are one (0: keep every point)
  double column_m = 0.5;   // points in one ground-plane column of this side are one obstacle
  double min_z_m = 0.05;   // points lower than this are ground and dropped
  double cell_m = 0.5;     // cell of the forest's spatial index
};

void describe(core::ConfigSchema& schema, const std::string& prefix, PointObstacleOptions& opts);

// The forest of point obstacles of `points` on `ground`; throws core::InputError for options
// out of range (non-positive radius, column or cell, negative merge).
Forest point_obstacle_forest(const std::vector<Vec3>& points, const PointObstacleOptions& opts = {},
                             Ground ground = Ground());

// Ground-plane extent of the points (an empty rectangle when there are none).
Rect points_extent(const std::vector<Vec3>& points);

}  // namespace thicket::world
