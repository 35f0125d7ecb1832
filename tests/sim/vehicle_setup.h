// The cameras and the trajectory library the simulator tests fly with (the defaults of
// thicket's configuration: front camera 0.1 m ahead, downward camera 5 cm below the body).
#pragma once

#include "thicket/core/camera.h"
#include "thicket/planning/trajectory_library.h"
#include "thicket/stack/flight_stack_options.h"

namespace thicket::sim::test {

inline core::PinholeCamera front_camera() {
  core::CameraOptions c;
  c.mount_xyz_m = {0.1, 0, 0};
  return core::PinholeCamera(c);
}

inline core::PinholeCamera down_camera() {
  core::CameraOptions c;
  c.mount_xyz_m = {0.0, 0.0, -0.05};
  c.mount_pitch_deg = 90.0;
  return core::PinholeCamera(c);
}

inline const planning::TrajectoryLibrary& library() {
  static const auto lib = planning::TrajectoryLibrary::build({});
  return lib;
}

// A stack of the given perception mode on the pose it is given (the truth, in the loop).
inline stack::FlightStackOptions stack_on_given_pose(stack::PerceptionMode perception) {
  stack::FlightStackOptions o;
  o.perception = perception;
  o.pose = stack::PoseSource::kExternal;
  return o;
}

inline stack::FlightStackOptions points_stack() {
  return stack_on_given_pose(stack::PerceptionMode::kPoints);
}

}  // namespace thicket::sim::test
