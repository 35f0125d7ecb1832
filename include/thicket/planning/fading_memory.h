// Fading memory of obstacle points (Dey, Shankar, Zeng et al., "Vision and Learning for
// Deliberative Monocular Cluttered Flight", sec. "Planning and Control"): every point carries
// a score that decays exponentially with its age,
//   score(t) = weight * exp(-(t - t_added) / tau_s),
// and is deleted once it falls below drop_below. Capacity is bounded: beyond it the oldest
// points go first. Radius queries use a uniform voxel grid over the points' bounding box
// (points sorted by cell, compact), rebuilt lazily after a change; a linear scan gives the
// same answers (brute force, for checks and benchmarks).
//
// Not thread-safe: even const queries may rebuild the index after add() or update().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thicket/core/geometry.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::planning {

struct FadingMemoryOptions {
  double tau_s = 1.5;         // time constant of the score's exponential decay
  double drop_below = 0.1;    // points whose score falls below this are deleted
  int capacity = 60000;       // most points kept; the oldest are dropped beyond it
  double index_cell_m = 0.5;  // side of a cell of the spatial index (voxel grid)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, FadingMemoryOptions& opts);

struct MemoryPoint {
  core::Vec3 p_local = core::Vec3::Zero();
  double t_added_s = 0;  // time it was added
  double weight = 1;     // score when new
  double score = 1;      // score at the memory's clock (now_s())
};

class FadingMemory {
 public:
  explicit FadingMemory(const FadingMemoryOptions& opts = {});

  // Adds points seen at time t_s (usually now_s()) with score `weight`; moves the clock to t_s
  // if it is later. Points beyond capacity are dropped, oldest first.
  void add(const std::vector<core::Vec3>& p_local, double t_s, double weight = 1.0);
  // Moves the clock to t_s (never backwards): rescores every point and deletes those below
  // drop_below.
  void update(double t_s);
  void clear();

  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  double now_s() const { return now_s_; }
  // In insertion (age) order, oldest first.
  const std::vector<MemoryPoint>& points() const { return points_; }
  const FadingMemoryOptions& options() const { return opts_; }

  // Sum of the scores of the points within radius_m (inclusive) of p_local.
  double score_within(const core::Vec3& p_local, double radius_m) const;
  // Indices (into points()) of the points within radius_m, in increasing order.
  std::vector<std::size_t> indices_within(const core::Vec3& p_local, double radius_m) const;
  // The same two by a linear scan over every point.
  double score_within_brute_force(const core::Vec3& p_local, double radius_m) const;
  std::vector<std::size_t> indices_within_brute_force(const core::Vec3& p_local,
                                                      double radius_m) const;

 private:
  void rescore();
  void ensure_index() const;

  const FadingMemoryOptions opts_;
  std::vector<MemoryPoint> points_;
  double now_s_ = 0;

  // Voxel grid: cell_start_[c] .. cell_start_[c + 1] index sorted_ (point indices by cell).
  struct IndexedPoint {
    float x, y, z, score;
    std::uint32_t index;
  };
  mutable bool index_dirty_ = true;
  mutable core::Vec3 origin_ = core::Vec3::Zero();
  mutable double cell_m_ = 0.5;
  mutable int nx_ = 0, ny_ = 0, nz_ = 0;
  mutable std::vector<std::uint32_t> cell_start_;
  mutable std::vector<IndexedPoint> sorted_;
};

}  // namespace thicket::planning
