// Plausible flight paths through a forest for training data (Dey, Shankar, Zeng et al., sec.
// "Monocular Depth Prediction": imagery recorded while driving and flying through forests).
// A vehicle flies towards +x at a random speed and flight height, wanders in heading, is
// pushed away from trunks it comes near and never passes closer than clearance_m to one; at
// every frame_spacing_m it yields a pair of body poses one camera period apart (the previous
// and the current frame of optical flow), with the tilt a quadrotor shows when it flies.
#pragma once

#include <string>
#include <vector>

#include "thicket/core/geometry.h"
#include "thicket/core/random.h"
#include "thicket/world/forest.h"
#include "thicket/world/generator.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::sim {

struct TrainingFlightOptions {
  double speed_min_m_s = 1.0;  // forward speed, uniform in [min, max] per flight
  double speed_max_m_s = 2.5;
  double height_min_m = 1.0;  // flight height above the ground, uniform per flight
  double height_max_m = 2.0;
  double camera_rate_hz = 30.0;   // front camera rate: the pair is 1 / rate apart
  double frame_spacing_m = 1.5;   // distance flown between two saved pairs
  double clearance_m = 0.6;       // no pose is nearer than this to a tree surface
  double avoid_radius_m = 3.0;    // trees nearer than this push the vehicle away
  double wander_rate_dps = 25.0;  // std dev of the random heading rate
  double max_pitch_deg = 8.0;     // nose-down tilt grows with speed up to this
  double max_roll_deg = 5.0;      // roll jitter, uniform in [-max, max]
};

void describe(core::ConfigSchema& schema, const std::string& prefix, TrainingFlightOptions& opts);

struct FramePairPoses {
  core::Pose T_world_body_prev;  // one camera period before
  core::Pose T_world_body;       // the frame that is labelled
  double speed_m_s = 0;
};

// `count` pose pairs inside `area` (flights restart at the low-x edge at a new lateral offset
// when they reach the far edge). Deterministic in `rng`. A forest too dense to hold `count`
// poses clearance_m from every tree is a core::InputError, never a shorter list.
std::vector<FramePairPoses> plan_training_flight(const world::Forest& forest,
                                                 const world::Rect& area, int count,
                                                 const TrainingFlightOptions& opts, core::Rng& rng);

}  // namespace thicket::sim
