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

struct DownFrameMessage {
  core::CameraFrame frame;
};
struct FrontFrameMessage {
  core::CameraFrame frame;
};
struct ResetMessage {
  core::Pose T_world_body = core::Pose::Identity();
};
struct GoalMessage {
  planning::Goal goal;
};
struct GyroCalibrationMessage {
  std::vector<core::ImuSample> at_rest;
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

}  // namespace thicket::stack
