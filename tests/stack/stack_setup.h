// What the stack tests share: the default library, a downward camera, a points-fed stack.
#pragma once

#include "thicket/stack/flight_stack.h"

namespace thicket::stack::test {

inline const planning::TrajectoryLibrary& library() {
  static const auto lib = planning::TrajectoryLibrary::build({});
  return lib;
}

inline core::PinholeCamera down_camera() {
  core::CameraOptions c = core::default_down_camera();
  return core::PinholeCamera(c);
}

// Obstacle points and an external pose: no images needed.
inline FlightStackOptions points_options() {
  FlightStackOptions o;
  o.perception = PerceptionMode::kPoints;
  o.pose = PoseSource::kExternal;
  return o;
}

}  // namespace thicket::stack::test
