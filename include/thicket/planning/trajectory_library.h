// The trajectory library of receding-horizon control (Dey, Shankar, Zeng et al., "Vision and
// Learning for Deliberative Monocular Cluttered Flight", sec. "Planning and Control": 78
// trajectories of 5 m chosen from 2401 by maximum dispersion).
//
// Candidates: a dynamically feasible model of the vehicle, flown at constant speed v with a
// bounded turn rate |w| <= max_turn_rate_rad_s, piecewise constant over `segments` equal
// lengths of the path; each segment takes one of `turn_rate_values` rates evenly spaced in
// [-max, max] (7 values over 4 segments: 7^4 = 2401 candidates). The path curvature is w / v.
// Planar by default (constant height); with three_d every candidate is also flown at each of
// `climb_rate_values` constant climb rates evenly spaced in [-max, max] (candidates times
// climb_rate_values).
//
// Selection: maximum dispersion (Green and Kelly, "Toward optimal sampling in the space of
// paths", ISRR 2007 / CMU-RI-TR 2006). Start from the straight path (the candidate nearest to
// it); then repeatedly add the candidate farthest from the set kept so far, where the distance
// of a candidate to the set is its distance to the nearest member. The dispersion after each
// pick is the largest such distance left among all candidates (the covering radius of the kept
// set; it never grows).
//
// Path distance: the area between two paths along arc length,
//   d(a, b) = integral over s in [0, L] of |a(s) - b(s)| ds   (m^2),
// with a(s), b(s) the positions at the same arc length s, by the trapezoid rule over
// `metric_samples` points evenly spaced in s. For paths from a common start it is the area
// swept by the segment joining the two paths' points at equal progress, which is the area
// between them when they do not cross; it is a metric on paths (a weighted L1 norm of their
// difference), so the greedy selection's 2-approximation bound of the dispersion holds.
#pragma once

#include <string>
#include <vector>

#include "thicket/planning/trajectory.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::planning {

struct TrajectoryLibraryOptions {
  int turn_rate_values = 7;          // turn rates per segment, evenly spaced in [-max, max]
  int segments = 4;                  // pieces of constant turn rate, of equal length
  double length_m = 5.0;             // horizontal arc length of every trajectory
  double speed_m_s = 2.0;            // constant speed of the model (curvature = turn rate / v)
  double max_turn_rate_rad_s = 0.8;  // bound of the turn rate
  int select = 78;                   // trajectories kept by maximum dispersion
  double sample_step_m = 0.1;        // arc-length spacing of the stored samples
  int metric_samples = 26;           // points along s for the path distance (trapezoid rule)
  bool three_d = false;              // also vary a constant climb rate per candidate
  int climb_rate_values = 3;         // climb rates, evenly spaced in [-max, max] (three_d)
  double max_climb_rate_m_s = 0.5;   // bound of the climb rate (three_d)

  // turn_rate_values^segments (times climb_rate_values when three_d).
  long long candidate_count() const;
};

// Registers `opts` under `prefix` (e.g. "planning.library"), with the rule that select is at
// most the number of candidates.
void describe(core::ConfigSchema& schema, const std::string& prefix,
              TrajectoryLibraryOptions& opts);

// Every candidate of the model, candidate i numbered with the first segment's rate index as
// the most significant digit (then the climb rate index, in 3-D, most significant of all).
std::vector<Trajectory> roll_out_candidates(const TrajectoryLibraryOptions& opts);

// The area between two paths along arc length (see above), over the shorter length.
double path_distance(const Trajectory& a, const Trajectory& b, int metric_samples);

struct DispersionSelection {
  std::vector<int> picked;         // indices into the candidates, in pick order
  std::vector<double> dispersion;  // after each pick: max over candidates of distance to set
};

// Greedy maximum-dispersion selection of `count` of `candidates` (all when count exceeds
// them), starting from the candidate nearest to the straight path of the same length. Ties go
// to the lower index, so the result is deterministic.
DispersionSelection select_max_dispersion(const std::vector<Trajectory>& candidates, int count,
                                          int metric_samples);

class TrajectoryLibrary {
 public:
  TrajectoryLibrary() = default;
  TrajectoryLibrary(std::vector<Trajectory> trajectories, std::vector<double> dispersion,
                    const TrajectoryLibraryOptions& opts);

  // Rolls out the candidates and keeps opts.select of them. Throws core::InputError when the
  // options cannot give a library (no candidate, select < 1).
  static TrajectoryLibrary build(const TrajectoryLibraryOptions& opts);

  // YAML with the options, every trajectory's controls and samples [x, y, z, yaw, s], and the
  // dispersion after each pick; every write checked and synced (stage `path` for atomicity).
  void write_yaml(const std::string& path) const;
  // Throws core::InputError naming the file (and line) for anything malformed.
  static TrajectoryLibrary read_yaml(const std::string& path);

  const std::vector<Trajectory>& trajectories() const { return trajectories_; }
  const std::vector<double>& dispersion() const { return dispersion_; }
  const TrajectoryLibraryOptions& options() const { return opts_; }
  std::size_t size() const { return trajectories_.size(); }
  const Trajectory& operator[](std::size_t i) const { return trajectories_[i]; }

 private:
  std::vector<Trajectory> trajectories_;
  std::vector<double> dispersion_;
  TrajectoryLibraryOptions opts_;
};

}  // namespace thicket::planning
