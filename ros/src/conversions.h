// thicket's sensor, command and status types to and from ROS messages (sensor_msgs,
// geometry_msgs, nav_msgs, diagnostic_msgs). Stamps go through whole nanoseconds
// (core::to_nanoseconds), so a stamp read back equals core::canonical_time of the one sent.
// Images: 8-bit BGR or grey as bgr8 / mono8, depth as 32FC1 (metres); images received go
// through cv_bridge (image_in.cc, the flight node only).
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/Range.h>

#include <string>

#include "thicket/core/camera.h"
#include "thicket/core/command.h"
#include "thicket/core/sensor_data.h"
#include "thicket/stack/flight_stack.h"
#include "topics.h"

namespace thicket::ros1 {

ros::Time to_ros_time(core::Seconds t_s);  // t_s >= 0
core::Seconds from_ros_time(const ros::Time& t);

sensor_msgs::CameraInfo camera_info_msg(const core::PinholeIntrinsics& k, const ros::Time& t,
                                        const std::string& frame);
sensor_msgs::ImagePtr image_msg(const cv::Mat& image, const ros::Time& t, const std::string& frame);
// 8-bit BGR (colour encodings) or grey (mono), or 32FC1 for `depth`; core::InputError naming
// `what` for an encoding that cannot be read.
cv::Mat image_of(const sensor_msgs::Image& msg, bool depth, const std::string& what);

sensor_msgs::Imu imu_msg(const core::ImuSample& s, const ros::Time& t);
core::ImuSample imu_of(const sensor_msgs::Imu& msg);

// REP 117: no return within range is +inf.
sensor_msgs::Range range_msg(const core::SonarReading& r, const ros::Time& t);
core::SonarReading range_of(const sensor_msgs::Range& msg);

geometry_msgs::Pose pose_msg(const core::Pose& T);
core::Pose pose_of(const geometry_msgs::Pose& msg);

// Points as x, y, z FLOAT64 fields (body frame).
sensor_msgs::PointCloud2 cloud_msg(const core::PointSet& points, const ros::Time& t);
core::PointSet points_of(const sensor_msgs::PointCloud2& msg);  // x, y, z FLOAT32 or FLOAT64

geometry_msgs::TwistStamped twist_msg(const core::MotionCommand& cmd, const ros::Time& t);
core::MotionCommand command_of(const geometry_msgs::TwistStamped& msg);

nav_msgs::Odometry odometry_msg(const core::Pose& T_world_body, const ros::Time& t,
                                const std::string& frame, const std::string& child_frame);

diagnostic_msgs::KeyValue key_value(const std::string& key, const std::string& value);

// Every field of the status as key-values (doubles to 17 digits, so they read back equal);
// level OK, WARN for a failsafe or a plan other than ok, ERROR when holding.
diagnostic_msgs::DiagnosticStatus status_msg(const stack::StackStatus& s);
stack::StackStatus status_of(const diagnostic_msgs::DiagnosticStatus& msg);

}  // namespace thicket::ros1
