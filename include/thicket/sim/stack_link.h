// What the simulator flies: a flight stack in this process, or one reached over ROS
// (ros/: thicket fly --ros). The simulator hands it stamped sensor messages and the
// operator's actions (goal, gyro calibration at rest, reset where the vehicle was put) and at
// every control step takes the command, the status and the estimated pose back.
#pragma once

#include <vector>

#include "thicket/core/sensor_data.h"
#include "thicket/planning/planner.h"
#include "thicket/sim/sensor_rig.h"
#include "thicket/sim/vehicle_state.h"
#include "thicket/stack/flight_stack.h"
#include "thicket/stack/message_inbox.h"

namespace thicket::sim {

class StackLink : public SensorSink {
 public:
  // The stack's options (the loop's rates, speed, height and modes come from them).
  virtual const stack::FlightStackOptions& options() const = 0;
  virtual void add_pose(const core::PoseReading& pose) = 0;
  virtual void add_front_frame(const core::CameraFrame& frame) = 0;
  virtual void add_depth(const core::DepthFrame& frame) = 0;
  virtual void add_points(const core::PointSet& points) = 0;
  virtual void set_goal(const planning::Goal& goal_world, core::Seconds t_s) = 0;
  virtual void calibrate_gyro(const std::vector<core::ImuSample>& at_rest, core::Seconds t_s) = 0;
  virtual void reset(const core::Pose& T_world_body, core::Seconds t_s) = 0;
  // The command and status at t_s, after every message given before.
  virtual stack::StackOutput step(core::Seconds t_s) = 0;
  // The estimated body pose at the last step.
  virtual core::Pose T_world_body_estimate() const = 0;
  // The stack itself when it runs in this process (its memories and plan for pictures).
  virtual const stack::FlightStack* local() const { return nullptr; }
};

// Sees everything a link is given and returns, in order (a flight recorder: thicket fly --bag).
class FlightRecorder {
 public:
  virtual ~FlightRecorder() = default;
  virtual void message(const stack::StackMessage& message) = 0;  // StepMessage for a step
  virtual void output(const stack::StackOutput& out, const core::Pose& T_world_body_estimate) = 0;
  virtual void truth(core::Seconds t_s, const VehicleState& state) = 0;
  // The flight ended normally (a recorder destroyed without it may drop what it wrote).
  virtual void finish() {}
};

// A FlightStack in this process, fed through a MessageInbox (the order the ROS node uses).
class InProcessStack : public StackLink {
 public:
  explicit InProcessStack(stack::FlightStack& stack) : stack_(stack) {}
  const stack::FlightStackOptions& options() const override { return stack_.options(); }
  void add_imu(const core::ImuSample& s) override { inbox_.add(s); }
  void add_range(const core::SonarReading& r) override { inbox_.add(r); }
  void add_down_frame(const core::CameraFrame& f) override {
    inbox_.add(stack::DownFrameMessage{f});
  }
  void add_pose(const core::PoseReading& p) override { inbox_.add(p); }
  void add_front_frame(const core::CameraFrame& f) override {
    inbox_.add(stack::FrontFrameMessage{f});
  }
  void add_depth(const core::DepthFrame& f) override { inbox_.add(f); }
  void add_points(const core::PointSet& p) override { inbox_.add(p); }
  void set_goal(const planning::Goal& g, core::Seconds t_s) override {
    inbox_.add(stack::GoalMessage{g, t_s});
  }
  void calibrate_gyro(const std::vector<core::ImuSample>& at_rest, core::Seconds t_s) override {
    inbox_.add(stack::GyroCalibrationMessage{at_rest, t_s});
  }
  void reset(const core::Pose& T, core::Seconds t_s) override {
    inbox_.add(stack::ResetMessage{T, t_s});
  }
  stack::StackOutput step(core::Seconds t_s) override {
    const stack::StackOutput out = inbox_.step(t_s, stack_);
    estimate_ = stack_.T_world_body(out.status.t_s);
    return out;
  }
  core::Pose T_world_body_estimate() const override { return estimate_; }
  const stack::FlightStack* local() const override { return &stack_; }

 private:
  stack::FlightStack& stack_;
  stack::MessageInbox inbox_;
  core::Pose estimate_ = core::Pose::Identity();
};

// Passes everything to `inner` and shows it to `recorder`.
class RecordedLink : public StackLink {
 public:
  RecordedLink(StackLink& inner, FlightRecorder& recorder) : in_(inner), rec_(recorder) {}
  const stack::FlightStackOptions& options() const override { return in_.options(); }
  void add_imu(const core::ImuSample& s) override {
    rec_.message(s);
    in_.add_imu(s);
  }
  void add_range(const core::SonarReading& r) override {
    rec_.message(r);
    in_.add_range(r);
  }
  void add_down_frame(const core::CameraFrame& f) override {
    rec_.message(stack::DownFrameMessage{f});
    in_.add_down_frame(f);
  }
  void add_pose(const core::PoseReading& p) override {
    rec_.message(p);
    in_.add_pose(p);
  }
  void add_front_frame(const core::CameraFrame& f) override {
    rec_.message(stack::FrontFrameMessage{f});
    in_.add_front_frame(f);
  }
  void add_depth(const core::DepthFrame& f) override {
    rec_.message(f);
    in_.add_depth(f);
  }
  void add_points(const core::PointSet& p) override {
    rec_.message(p);
    in_.add_points(p);
  }
  void set_goal(const planning::Goal& g, core::Seconds t_s) override {
    rec_.message(stack::GoalMessage{g, t_s});
    in_.set_goal(g, t_s);
  }
  void calibrate_gyro(const std::vector<core::ImuSample>& at_rest, core::Seconds t_s) override {
    rec_.message(stack::GyroCalibrationMessage{at_rest, t_s});
    in_.calibrate_gyro(at_rest, t_s);
  }
  void reset(const core::Pose& T, core::Seconds t_s) override {
    rec_.message(stack::ResetMessage{T, t_s});
    in_.reset(T, t_s);
  }
  stack::StackOutput step(core::Seconds t_s) override {
    rec_.message(stack::StepMessage{t_s});
    const stack::StackOutput out = in_.step(t_s);
    rec_.output(out, in_.T_world_body_estimate());
    return out;
  }
  core::Pose T_world_body_estimate() const override { return in_.T_world_body_estimate(); }
  const stack::FlightStack* local() const override { return in_.local(); }

 private:
  StackLink& in_;
  FlightRecorder& rec_;
};

}  // namespace thicket::sim
