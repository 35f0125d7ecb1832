#include "thicket/stack/message_log.h"

#include "thicket/core/overloaded.h"
#include "thicket/stack/flight_stack.h"

namespace thicket::stack {

using core::Overloaded;

bool deliver(const StackMessage& message, FlightStack& stack, StackOutput* out) {
  bool stepped = false;
  std::visit(Overloaded{
                 [&](const core::ImuSample& m) { stack.add_imu(m); },
                 [&](const core::SonarReading& m) { stack.add_range(m); },
                 [&](const DownFrameMessage& m) { stack.add_down_frame(m.frame); },
                 [&](const FrontFrameMessage& m) { stack.add_front_frame(m.frame); },
                 [&](const core::DepthFrame& m) { stack.add_depth(m); },
                 [&](const core::PointSet& m) { stack.add_points(m); },
                 [&](const core::PoseReading& m) { stack.add_pose(m); },
                 [&](const ResetMessage& m) { stack.reset(m.T_world_body); },
                 [&](const GoalMessage& m) { stack.set_goal(m.goal); },
                 [&](const GyroCalibrationMessage& m) { stack.calibrate_gyro(m.at_rest); },
                 [&](const StepMessage& m) {
                   const StackOutput o = stack.step(m.t_s);
                   if (out) *out = o;
                   stepped = true;
                 },
             },
             message);
  return stepped;
}

core::Seconds stamp_of(const StackMessage& message) {
  return std::visit(Overloaded{
                        [](const DownFrameMessage& m) { return m.frame.t_s; },
                        [](const FrontFrameMessage& m) { return m.frame.t_s; },
                        [](const auto& m) { return m.t_s; },
                    },
                    message);
}

std::vector<core::MotionCommand> replay(const MessageLog& log, FlightStack& stack) {
  std::vector<core::MotionCommand> commands;
  for (const auto& message : log.messages) {
    StackOutput out;
    if (deliver(message, stack, &out)) commands.push_back(out.command);
  }
  return commands;
}

}  // namespace thicket::stack
