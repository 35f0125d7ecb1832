#include "thicket/stack/message_inbox.h"

#include <algorithm>
#include <stdexcept>

#include "thicket/core/overloaded.h"
#include "thicket/core/timestamp.h"

namespace thicket::stack {

using core::Overloaded;

namespace {

void set_stamp(StackMessage& message, core::Seconds t_s) {
  std::visit(Overloaded{
                 [&](DownFrameMessage& m) { m.frame.t_s = t_s; },
                 [&](FrontFrameMessage& m) { m.frame.t_s = t_s; },
                 [&](auto& m) { m.t_s = t_s; },
             },
             message);
}

}  // namespace

int kind_rank(const StackMessage& message) {
  return std::visit(Overloaded{
                        [](const GoalMessage&) { return 0; },
                        [](const GyroCalibrationMessage&) { return 1; },
                        [](const ResetMessage&) { return 2; },
                        [](const core::ImuSample&) { return 3; },
                        [](const core::SonarReading&) { return 4; },
                        [](const DownFrameMessage&) { return 5; },
                        [](const core::PoseReading&) { return 6; },
                        [](const FrontFrameMessage&) { return 7; },
                        [](const core::DepthFrame&) { return 7; },
                        [](const core::PointSet&) { return 7; },
                        [](const StepMessage&) { return 8; },
                    },
                    message);
}

void MessageInbox::add(StackMessage message) {
  if (std::holds_alternative<StepMessage>(message)) {
    throw std::invalid_argument("MessageInbox::add: a step is not queued (call step)");
  }
  const std::int64_t ns = core::to_nanoseconds(stamp_of(message));
  set_stamp(message, core::from_nanoseconds(ns));
  const int rank = kind_rank(message);
  queue_.push_back({ns, rank, arrivals_++, std::move(message)});
}

StackOutput MessageInbox::step(core::Seconds t_s, FlightStack& stack) {
  const std::int64_t now_ns = core::to_nanoseconds(t_s);
  auto due_end = std::stable_partition(queue_.begin(), queue_.end(),
                                       [&](const Entry& e) { return e.stamp_ns <= now_ns; });
  std::sort(queue_.begin(), due_end, [](const Entry& a, const Entry& b) {
    if (a.stamp_ns != b.stamp_ns) return a.stamp_ns < b.stamp_ns;
    if (a.rank != b.rank) return a.rank < b.rank;
    return a.arrival < b.arrival;
  });
  for (auto it = queue_.begin(); it != due_end; ++it) deliver(it->message, stack);
  queue_.erase(queue_.begin(), due_end);
  StackOutput out;
  deliver(StepMessage{core::from_nanoseconds(now_ns)}, stack, &out);
  return out;
}

}  // namespace thicket::stack
