// The simulator's side of ROS (thicket fly --ros, thicket fly --bag): a plain C++ interface,
// free of ROS headers, so that C++20 code (apps/) can use the C++17 adapter.
//   connect_flight_node  the stack behind a sim::StackLink is a thicket_flight_node reached
//                        over ROS topics, in lockstep (thicket_ros/topics.h gives the protocol)
//   open_bag_recorder    a sim::FlightRecorder writing the flight's sensor messages, the
//                        stack's commands and status, and the true pose into a rosbag
#pragma once

#include <memory>
#include <string>

#include "thicket/sim/stack_link.h"

namespace thicket::ros1 {

struct RosLinkOptions {
  std::string node_name = "thicket_sim";  // this process's ROS node name
  double connect_timeout_s = 30.0;        // waiting for the flight node's topics
  double step_timeout_s = 30.0;           // waiting for the flight node's answer to a step
};

// Connects to the ROS master of the environment (ROS_MASTER_URI) and waits for a
// thicket_flight_node (~lockstep true) on the topics of `so`'s perception and pose modes.
// core::InputError when no master or no node answers in time.
std::unique_ptr<sim::StackLink> connect_flight_node(const stack::FlightStackOptions& so,
                                                    const RosLinkOptions& opts = {});

// Writes everything the flight's stack is given and returns into `path` (a .bag), in the
// topics and lockstep markers of the ROS world, so that the bag plays into a flight node.
// core::InputError naming the path when it cannot be written. The bag is complete when the
// recorder is destroyed (written under a temporary name, renamed into place).
std::unique_ptr<sim::FlightRecorder> open_bag_recorder(const std::string& path);

}  // namespace thicket::ros1
