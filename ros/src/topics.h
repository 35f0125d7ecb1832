// The topics of thicket's ROS world and the lockstep protocol between a simulator (or a bag)
// and thicket_flight_node.
//
// Sensors (in):   front/image_raw, front/camera_info, down/image_raw, down/camera_info, imu,
//                 range, depth (32FC1) + depth/camera_info, points (PointCloud2, body frame),
//                 odom_in (nav_msgs/Odometry, an external pose).
// Operator (in):  goal (PoseStamped: origin and direction, x of the orientation), reset
//                 (PoseStamped: where the vehicle was put), imu/at_rest (IMU samples at rest,
//                 the gyro calibration; stamped at the calibration's time).
// Out:            cmd_vel (TwistStamped, yaw-aligned body frame), odom (nav_msgs/Odometry),
//                 plan (nav_msgs/Path), library (MarkerArray), status (DiagnosticArray).
// Simulator:      /clock, ground_truth/odom.
//
// Lockstep (~lockstep true): the simulator publishes a step's messages and then, on sim/step,
// a DiagnosticStatus whose values are "t_ns" (the step's time) and, per input topic, the
// number of messages published on it since the start. The node steps when it has received
// that many on every topic, and feeds them through a stack::MessageInbox, so the arrival
// interleaving of topics never changes the commands. It answers with cmd_vel, odom and status
// stamped at the step's time.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

namespace thicket::ros1 {

namespace topic {
inline constexpr const char* kFrontImage = "front/image_raw";
inline constexpr const char* kFrontInfo = "front/camera_info";
inline constexpr const char* kDownImage = "down/image_raw";
inline constexpr const char* kDownInfo = "down/camera_info";
inline constexpr const char* kImu = "imu";
inline constexpr const char* kRange = "range";
inline constexpr const char* kDepth = "depth";
inline constexpr const char* kDepthInfo = "depth/camera_info";
inline constexpr const char* kPoints = "points";
inline constexpr const char* kOdomIn = "odom_in";
inline constexpr const char* kGoal = "goal";
inline constexpr const char* kReset = "reset";
inline constexpr const char* kImuAtRest = "imu/at_rest";
inline constexpr const char* kStep = "sim/step";
inline constexpr const char* kCmdVel = "cmd_vel";
inline constexpr const char* kOdom = "odom";
inline constexpr const char* kPlan = "plan";
inline constexpr const char* kLibrary = "library";
inline constexpr const char* kStatus = "status";
inline constexpr const char* kTruth = "ground_truth/odom";
}  // namespace topic

// Frame names.
inline constexpr const char* kWorldFrame = "world";  // the estimate's (odometry) world
inline constexpr const char* kBodyFrame = "base_link";
inline constexpr const char* kFrontFrame = "front_camera";
inline constexpr const char* kDownFrame = "down_camera";
inline constexpr const char* kTruthFrame = "sim_world";  // the simulator's world

// Messages per input topic since the start (the lockstep counts).
using TopicCounts = std::map<std::string, std::uint64_t>;

}  // namespace thicket::ros1
