// Sensor and operator messages of several streams, arriving in any interleaving (each stream
// in time order, as over ROS topics), handed to a FlightStack in one order that does not
// depend on the interleaving: by stamp, in whole nanoseconds (core::canonical_time, which
// every stamp is rounded to), then by kind (goal, gyro calibration, reset, IMU, range,
// downward frame, pose, perception input), then arrival. The simulator's loop and the ROS
// node both feed their stack through one, so the same messages give the same commands.
#pragma once

#include <cstddef>
#include <vector>

#include "thicket/stack/flight_stack.h"
#include "thicket/stack/message_log.h"

namespace thicket::stack {

class MessageInbox {
 public:
  // Queues a message (a StepMessage is refused: call step). Its stamp is made canonical.
  void add(StackMessage message);
  // Hands every queued message stamped at or before t_s to `stack`, in the order above, then
  // steps it at canonical_time(t_s). Later messages stay queued.
  StackOutput step(core::Seconds t_s, FlightStack& stack);
  std::size_t pending() const { return queue_.size(); }

 private:
  struct Entry {
    std::int64_t stamp_ns;
    int rank;
    long arrival;
    StackMessage message;
  };
  std::vector<Entry> queue_;
  long arrivals_ = 0;
};

// The rank of a message's kind in the order above (StepMessage last).
int kind_rank(const StackMessage& message);

}  // namespace thicket::stack
