#include "topics.h"

#include <variant>

#include "thicket/core/overloaded.h"

namespace thicket::ros1 {

using core::Overloaded;

void count_message(const stack::StackMessage& message, TopicCounts& counts) {
  std::visit(Overloaded{
                 [&](const core::ImuSample&) { ++counts[topic::kImu]; },
                 [&](const core::SonarReading&) { ++counts[topic::kRange]; },
                 [&](const stack::DownFrameMessage&) {
                   ++counts[topic::kDownImage];
                   ++counts[topic::kDownInfo];
                 },
                 [&](const stack::FrontFrameMessage&) {
                   ++counts[topic::kFrontImage];
                   ++counts[topic::kFrontInfo];
                 },
                 [&](const core::DepthFrame&) {
                   ++counts[topic::kDepth];
                   ++counts[topic::kDepthInfo];
                 },
                 [&](const core::PointSet&) { ++counts[topic::kPoints]; },
                 [&](const core::PoseReading&) { ++counts[topic::kOdomIn]; },
                 [&](const stack::ResetMessage&) { ++counts[topic::kReset]; },
                 [&](const stack::GoalMessage&) { ++counts[topic::kGoal]; },
                 [&](const stack::GyroCalibrationMessage& m) {
                   counts[topic::kImuAtRest] += m.at_rest.size();
                 },
                 [&](const stack::StepMessage&) {},
             },
             message);
}

}  // namespace thicket::ros1
