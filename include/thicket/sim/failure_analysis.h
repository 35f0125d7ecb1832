// Failure analysis of interventions (Dey, Shankar, Zeng et al., sec. "Experiments", results (b):
// "The type of failures are broken down by the type of obstacle the drone failed to avoid, or
// whether the obstacle was not in the field-of-view"): each collision is one of large tree,
// thin tree, foliage (branches and leaves) or narrow field of view. The paper does not say how
// its FOV cases were judged; here a collision is narrow_fov when the point hit was never in
// the front camera's view (inside the image, in front, within range, not hidden behind another
// obstacle) in any perception frame of the last view_window_s. Otherwise the part hit decides:
// a branch or foliage is foliage, a trunk a large or thin tree by its diameter at breast
// height.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "thicket/core/camera.h"
#include "thicket/core/geometry.h"
#include "thicket/world/forest.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

// kLost is not a collision: the vehicle made no progress toward the goal for
// sim.flight.lost_after_s and the pilot brought it back (sim/flight_loop.h).
enum class FailureKind { kLargeTree = 0, kThinTree = 1, kFoliage = 2, kNarrowFov = 3, kLost = 4 };
inline constexpr int kFailureKindCount = 5;
// "large_tree", "thin_tree", "foliage", "narrow_fov", "lost".
const char* failure_name(FailureKind kind);

struct FailureOptions {
  double view_window_s = 2.0;  // the point hit must have been in view within this long before
  double view_range_m = 10.0;  // farther from the camera is not in view (the perception's range)
  double large_dbh_m = 0.25;   // trunks at least this thick are large trees (as sim.encounters)
};

void describe(core::ConfigSchema& schema, const std::string& prefix, FailureOptions& opts);

// The front camera's poses at the recent perception frames; keeps those within keep_s of the
// latest (keep_s should be at least FailureOptions::view_window_s).
class ViewHistory {
 public:
  struct View {
    double t_s = 0;
    core::Pose T_world_camera = core::Pose::Identity();
  };

  explicit ViewHistory(double keep_s = 2.0) : keep_s_(keep_s) {}
  // Times in increasing order (an earlier time than the latest clears the history first).
  void record(double t_s, const core::Pose& T_world_camera);
  void clear() { views_.clear(); }
  const std::deque<View>& views() const { return views_; }

 private:
  double keep_s_;
  std::deque<View> views_;
};

// The point of the part hit (the contact's tree and obstacle kind) nearest to the centre of
// the vehicle's sphere; the centre itself when the forest holds no such part.
core::Vec3 contact_point(const world::Forest& forest, const world::Contact& contact,
                         const core::Vec3& center_world);

// Whether p_world, on the tree of stem obstacle_id, is in view of the camera at
// T_world_camera: in front of it, inside the image, within range_m, and a ray from the camera
// towards it reaches it (within 5 cm) or meets the same tree first. `occluders` says what
// hides it (skip_crowns for bare trees, as the renderer's illumination().bare_trees).
bool in_view(const world::Forest& forest, const core::PinholeCamera& camera,
             const core::Pose& T_world_camera, const core::Vec3& p_world, std::uint64_t obstacle_id,
             double range_m, const world::RayFilter& occluders = {});

// The class of the collision `contact` of the vehicle's sphere centred at p_world at t_s.
// `history` holds the front camera's recent views; `forest` is the one the collision happened
// in (its trees also serve for the occlusion of the earlier views).
FailureKind classify_failure(const world::Forest& forest, const core::PinholeCamera& front,
                             const ViewHistory& history, const world::Contact& contact,
                             const core::Vec3& p_world, double t_s, const FailureOptions& opts,
                             const world::RayFilter& occluders = {});

}  // namespace thicket::sim
