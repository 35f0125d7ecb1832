// A recording of everything a FlightStack was given, in order, and the commands it returned:
// replayed into a fresh stack built with the same options, it gives the same commands (the
// stack is a function of its inputs).
#pragma once

#include <variant>
#include <vector>

#include "thicket/core/command.h"
#include "thicket/core/sensor_data.h"
#include "thicket/planning/planner.h"

namespace thicket::stack {

class FlightStack;
struct StackOutput;

struct DownFrameMessage {
  core::CameraFrame frame;
};
struct FrontFrameMessage {
  core::CameraFrame frame;
};
// Operator messages carry the time they were given at (the stack itself ignores it; a
// MessageInbox orders by it).
struct ResetMessage {
  core::Pose T_world_body = core::Pose::Identity();
  core::Seconds t_s = 0;
};
struct GoalMessage {
  planning::Goal goal;
  core::Seconds t_s = 0;
};
struct GyroCalibrationMessage {
  std::vector<core::ImuSample> at_rest;
  core::Seconds t_s = 0;
};
struct StepMessage {
  core::Seconds t_s = 0;
};

using StackMessage =
    std::variant<core::ImuSample, core::SonarReading, DownFrameMessage, FrontFrameMessage,
                 core::DepthFrame, core::PointSet, core::PoseReading, ResetMessage, GoalMessage,
                 GyroCalibrationMessage, StepMessage>;

struct MessageLog {
  std::vector<StackMessage> messages;         // images are deep copies
  std::vector<core::MotionCommand> commands;  // one per StepMessage, as returned
};

// Feeds every message of `log` into `stack` in order; the commands its steps return.
std::vector<core::MotionCommand> replay(const MessageLog& log, FlightStack& stack);

// Hands one message to `stack`; for a StepMessage, steps it, writes its output into `out`
// (when given) and returns true.
bool deliver(const StackMessage& message, FlightStack& stack, StackOutput* out = nullptr);

// The time a message was given at (its stamp).
core::Seconds stamp_of(const StackMessage& message);

}  // namespace thicket::stack
