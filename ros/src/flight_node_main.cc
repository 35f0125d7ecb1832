// thicket_flight_node: the flight stack on a vehicle (see flight_node.h; parameters ~config,
// ~model, ~perception, ~pose, ~multiple_predictions, ~lockstep, ~control_rate_hz,
// ~input_timeout_s). Exit 2 for bad input (a bad ~config key, a camera that does not fit).
#include <iostream>

#include "flight_node.h"
#include "thicket/core/errors.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "thicket_flight_node");
  try {
    ros::NodeHandle nh, pnh("~");
    const auto opts = thicket::ros1::read_node_options(pnh);
    thicket::ros1::FlightNode node(nh, opts);
    ROS_INFO("thicket_flight_node: ready (%s)", opts.lockstep ? "lockstep" : "on ROS time");
    ros::spin();
    std::cerr << "thicket_flight_node: " << node.steps() << " steps; " << node.latency_report()
              << "\n";
    if (node.fatal()) {
      std::cerr << "thicket_flight_node: " << *node.fatal() << "\n";
      return 2;
    }
  } catch (const thicket::core::InputError& e) {
    std::cerr << "thicket_flight_node: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
