// The true kinematic state of a simulated vehicle, shared by the quadrotor and the rover and
// read by the sensor models (IMU, sonar, encoders, cameras).
#pragma once

#include "thicket/core/geometry.h"
#include "thicket/core/sensor_data.h"

namespace thicket::sim {

struct VehicleState {
  core::Seconds t_s = 0;                             // simulation time
  core::Pose T_world_body = core::Pose::Identity();  // body pose in the world
  core::Vec3 v_world_m_s = core::Vec3::Zero();       // velocity of the body origin, world
  core::Vec3 omega_body_rad_s = core::Vec3::Zero();  // angular velocity, body frame
  core::Vec3 a_world_m_s2 = core::Vec3::Zero();      // acceleration of the origin, world
};

}  // namespace thicket::sim
