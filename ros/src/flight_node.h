// thicket_flight_node: stack::FlightStack on a vehicle (or in the simulator's ROS world).
// It subscribes the topics of thicket_ros's topics.h, feeds them through a
// stack::MessageInbox, steps the stack at ~control_rate_hz of ROS time (or, with ~lockstep,
// at each sim/step marker once every message it announces has arrived) and publishes the
// command, the odometry, the chosen trajectory, the library's fan and a status. It writes
// no control cycle of its own.
//
// Inputs are checked as they come: a camera_info that does not fit the model's (or the
// odometry's) camera stops the node with a message naming the topic; missing or stale inputs
// are named in status, and the stack's failsafe slows or holds the command.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/Range.h>

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera_fit.h"
#include "thicket/stack/message_inbox.h"
#include "thicket/stack/vehicle_config.h"
#include "topics.h"

namespace thicket::ros1 {

struct FlightNodeOptions {
  std::string config_path;  // ~config: a thicket YAML file ("" : defaults)
  std::string model_path;   // ~model: the depth model (monocular perception)
  stack::PerceptionMode perception = stack::PerceptionMode::kMonocular;  // ~perception
  stack::PoseSource pose = stack::PoseSource::kFlowOdometry;             // ~pose
  bool multiple_predictions = true;                                      // ~multiple_predictions
  bool lockstep = false;          // ~lockstep: step on sim/step markers
  double control_rate_hz = 50.0;  // ~control_rate_hz: steps per second of ROS time
  double input_timeout_s = 0.5;   // ~input_timeout_s: an input this old is named stale
};

// The private parameters of the node; core::InputError naming the parameter for a bad one.
FlightNodeOptions read_node_options(const ros::NodeHandle& private_nh);

class FlightNode {
 public:
  // Builds the stack (config, library, model) and subscribes; core::InputError on bad input.
  FlightNode(ros::NodeHandle& nh, const FlightNodeOptions& opts);
  // Set when an input stopped the node (a camera that does not fit): the message.
  const std::optional<std::string>& fatal() const { return fatal_; }
  long steps() const { return steps_; }
  // For the steps that used a new perception input: from that input's arrival to the command
  // published, and the stack's own work in the step (what it costs in process), p50 and p99.
  std::string latency_report() const;

 private:
  struct PendingImage {
    sensor_msgs::ImageConstPtr image;
    double arrival_wall_s;
  };
  struct Camera {
    Camera(const char* image, const char* info, const core::PinholeCamera& m)
        : image_topic(image), info_topic(info), model(m) {}
    const char* image_topic;
    const char* info_topic;
    core::PinholeCamera model;  // what the stack expects
    std::deque<PendingImage> images;
    std::deque<sensor_msgs::CameraInfoConstPtr> infos;
    std::optional<CameraFit> fit;
    double last_wall_s = -1;  // arrival of the last image
  };

  void guard(const std::function<void()>& f);
  void count(const char* topic) { ++received_[topic]; }
  void on_image(Camera& cam, const sensor_msgs::ImageConstPtr& m);
  void on_info(Camera& cam, const sensor_msgs::CameraInfoConstPtr& m);
  void pair(Camera& cam, bool use_latest_info);
  void on_step_marker(const diagnostic_msgs::DiagnosticStatusConstPtr& m);
  void try_lockstep();
  void on_timer(const ros::TimerEvent&);
  void step(core::Seconds t_s);
  void publish(const stack::StackOutput& out, const ros::Time& stamp);

  FlightNodeOptions opts_;
  stack::VehicleConfig config_;  // ~config
  std::unique_ptr<stack::FlightStack> stack_;
  stack::MessageInbox inbox_;
  Camera front_, down_, depth_;
  std::vector<core::ImuSample> at_rest_;
  core::Seconds at_rest_t_s_ = 0;

  TopicCounts received_;
  std::deque<std::pair<core::Seconds, TopicCounts>> markers_;
  std::optional<double> perceived_arrival_wall_s_;  // the perception input of the next step
  double last_imu_wall_s_ = -1, last_range_wall_s_ = -1;

  std::vector<ros::Subscriber> subs_;
  ros::Publisher cmd_pub_, odom_pub_, plan_pub_, library_pub_, status_pub_;
  ros::Timer timer_;
  std::optional<std::string> fatal_;
  long steps_ = 0;
  double step_ms_ = 0;  // wall time of the last inbox.step (the stack's own work)
  std::vector<double> frame_to_command_ms_, perceived_step_ms_;
};

}  // namespace thicket::ros1
