#include "thicket/stack/message_log.h"

#include "thicket/stack/flight_stack.h"

namespace thicket::stack {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace

std::vector<core::MotionCommand> replay(const MessageLog& log, FlightStack& stack) {
  std::vector<core::MotionCommand> commands;
  for (const auto& message : log.messages) {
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
                   [&](const StepMessage& m) { commands.push_back(stack.step(m.t_s).command); },
               },
               message);
  }
  return commands;
}

}  // namespace thicket::stack
