// A stack message as the ROS messages of the ROS world (topics.h), written to any sink with
// `template <class M> void write(const char* topic, const ros::Time& t, const M& msg)`: the
// simulator's publishers (ros_link.cc) or a bag (bag_recorder.cc). Counts what it writes on
// each input topic, for the lockstep markers.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseStamped.h>

#include <cmath>
#include <string>
#include <variant>

#include "conversions.h"
#include "thicket/core/timestamp.h"
#include "topics.h"

namespace thicket::ros1 {

template <class Sink>
class Emitter {
 public:
  explicit Emitter(Sink& sink) : sink_(sink) {}

  void emit(const stack::StackMessage& message) {
    std::visit([&](const auto& m) { this->one(m); }, message);
  }
  // The lockstep marker of a step at t_s, after every message of the step.
  void marker(core::Seconds t_s) {
    diagnostic_msgs::DiagnosticStatus m;
    m.name = "step";
    diagnostic_msgs::KeyValue kv;
    kv.key = "t_ns";
    kv.value = std::to_string(core::to_nanoseconds(t_s));
    m.values.push_back(kv);
    for (const auto& [name, n] : counts_) {
      kv.key = name;
      kv.value = std::to_string(n);
      m.values.push_back(kv);
    }
    sink_.write(topic::kStep, to_ros_time(t_s), m);
  }
  const TopicCounts& counts() const { return counts_; }

 private:
  // Every input message goes through here: written and counted.
  template <class M>
  void write(const char* name, const ros::Time& t, const M& msg) {
    sink_.write(name, t, msg);
    ++counts_[name];
  }
  void camera(const char* image_topic, const char* info_topic, const core::CameraFrame& f,
              const char* frame) {
    const ros::Time t = to_ros_time(f.t_s);
    write(info_topic, t, camera_info_msg(f.intrinsics, t, frame));
    write(image_topic, t, *image_msg(f.image, t, frame));
  }
  void one(const core::ImuSample& m) {
    write(topic::kImu, to_ros_time(m.t_s), imu_msg(m, to_ros_time(m.t_s)));
  }
  void one(const core::SonarReading& m) {
    write(topic::kRange, to_ros_time(m.t_s), range_msg(m, to_ros_time(m.t_s)));
  }
  void one(const stack::DownFrameMessage& m) {
    camera(topic::kDownImage, topic::kDownInfo, m.frame, kDownFrame);
  }
  void one(const stack::FrontFrameMessage& m) {
    camera(topic::kFrontImage, topic::kFrontInfo, m.frame, kFrontFrame);
  }
  void one(const core::DepthFrame& m) {
    const ros::Time t = to_ros_time(m.t_s);
    write(topic::kDepthInfo, t, camera_info_msg(m.intrinsics, t, kFrontFrame));
    write(topic::kDepth, t, *image_msg(m.depth_m, t, kFrontFrame));
  }
  void one(const core::PointSet& m) {
    write(topic::kPoints, to_ros_time(m.t_s), cloud_msg(m, to_ros_time(m.t_s)));
  }
  void one(const core::PoseReading& m) {
    const ros::Time t = to_ros_time(m.t_s);
    write(topic::kOdomIn, t, odometry_msg(m.T_world_body, t, kWorldFrame, kBodyFrame));
  }
  void one(const stack::ResetMessage& m) { pose(topic::kReset, m.t_s, m.T_world_body); }
  void one(const stack::GoalMessage& m) {
    // The direction as the orientation's x axis (yaw only: a goal line is horizontal).
    const core::Vec3& d = m.goal.direction_local;
    pose(topic::kGoal, m.t_s,
         core::pose_from_xyz_ypr(m.goal.origin_local, std::atan2(d.y(), d.x()), 0, 0));
  }
  void one(const stack::GyroCalibrationMessage& m) {
    const ros::Time t = to_ros_time(m.t_s);
    for (const auto& s : m.at_rest) write(topic::kImuAtRest, t, imu_msg(s, t));
  }
  void one(const stack::StepMessage&) {}
  void pose(const char* name, core::Seconds t_s, const core::Pose& T) {
    geometry_msgs::PoseStamped p;
    p.header.stamp = to_ros_time(t_s);
    p.header.frame_id = kWorldFrame;
    p.pose = pose_msg(T);
    write(name, p.header.stamp, p);
  }

  Sink& sink_;
  TopicCounts counts_;
};

}  // namespace thicket::ros1
