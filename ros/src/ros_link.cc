// The simulator's side of the lockstep protocol (topics.h): sim::StackLink over ROS.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <map>
#include <optional>

#include "emit.h"
#include "thicket/core/errors.h"
#include "thicket_ros/ros_world.h"

namespace thicket::ros1 {

namespace {

void init_ros(const std::string& name) {
  if (ros::isInitialized()) return;
  int argc = 1;
  char arg0[] = "thicket";
  char* argv[] = {arg0, nullptr};
  ros::init(argc, argv, name,
            ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  if (!ros::master::check()) {
    throw core::InputError("--ros: no ROS master at " + ros::master::getURI() +
                           " (start roscore, or set ROS_MASTER_URI)");
  }
}

// Publishers by topic name.
class Publishers {
 public:
  template <class M>
  void advertise(ros::NodeHandle& nh, const char* name) {
    pubs_[name] = nh.advertise<M>(name, 1000);
  }
  template <class M>
  void write(const char* name, const ros::Time&, const M& msg) {
    pubs_.at(name).publish(msg);
  }
  const std::map<std::string, ros::Publisher>& all() const { return pubs_; }

 private:
  std::map<std::string, ros::Publisher> pubs_;
};

class RosLink : public sim::StackLink {
 public:
  RosLink(const stack::FlightStackOptions& so, const RosLinkOptions& o) : so_(so), opts_(o) {
    init_ros(o.node_name);
    nh_ = std::make_unique<ros::NodeHandle>();
    nh_->setCallbackQueue(&queue_);
    ros::NodeHandle& nh = *nh_;
    pubs_.advertise<sensor_msgs::Imu>(nh, topic::kImu);
    pubs_.advertise<sensor_msgs::Range>(nh, topic::kRange);
    if (so.pose == stack::PoseSource::kFlowOdometry) {
      pubs_.advertise<sensor_msgs::Image>(nh, topic::kDownImage);
      pubs_.advertise<sensor_msgs::CameraInfo>(nh, topic::kDownInfo);
    } else {
      pubs_.advertise<nav_msgs::Odometry>(nh, topic::kOdomIn);
    }
    if (so.perception == stack::PerceptionMode::kMonocular) {
      pubs_.advertise<sensor_msgs::Image>(nh, topic::kFrontImage);
      pubs_.advertise<sensor_msgs::CameraInfo>(nh, topic::kFrontInfo);
    } else if (so.perception == stack::PerceptionMode::kDepthImage) {
      pubs_.advertise<sensor_msgs::Image>(nh, topic::kDepth);
      pubs_.advertise<sensor_msgs::CameraInfo>(nh, topic::kDepthInfo);
    } else {
      pubs_.advertise<sensor_msgs::PointCloud2>(nh, topic::kPoints);
    }
    pubs_.advertise<geometry_msgs::PoseStamped>(nh, topic::kGoal);
    pubs_.advertise<geometry_msgs::PoseStamped>(nh, topic::kReset);
    pubs_.advertise<sensor_msgs::Imu>(nh, topic::kImuAtRest);
    pubs_.advertise<diagnostic_msgs::DiagnosticStatus>(nh, topic::kStep);
    clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    subs_.push_back(nh.subscribe<geometry_msgs::TwistStamped>(
        topic::kCmdVel, 100, [this](const auto& m) { cmd_[m->header.stamp] = command_of(*m); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs_.push_back(nh.subscribe<nav_msgs::Odometry>(
        topic::kOdom, 100,
        [this](const auto& m) { odom_[m->header.stamp] = pose_of(m->pose.pose); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs_.push_back(nh.subscribe<diagnostic_msgs::DiagnosticArray>(
        topic::kStatus, 100,
        [this](const auto& m) {
          if (!m->status.empty()) status_[m->header.stamp] = status_of(m->status[0]);
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    wait_for_node();
  }

  const stack::FlightStackOptions& options() const override { return so_; }
  void add_imu(const core::ImuSample& s) override { emit_.emit(s); }
  void add_range(const core::SonarReading& r) override { emit_.emit(r); }
  void add_down_frame(const core::CameraFrame& f) override {
    emit_.emit(stack::DownFrameMessage{f});
  }
  void add_pose(const core::PoseReading& p) override { emit_.emit(p); }
  void add_front_frame(const core::CameraFrame& f) override {
    emit_.emit(stack::FrontFrameMessage{f});
  }
  void add_depth(const core::DepthFrame& f) override { emit_.emit(f); }
  void add_points(const core::PointSet& p) override { emit_.emit(p); }
  void set_goal(const planning::Goal& g, core::Seconds t_s) override {
    emit_.emit(stack::GoalMessage{g, t_s});
  }
  void calibrate_gyro(const std::vector<core::ImuSample>& at_rest, core::Seconds t_s) override {
    emit_.emit(stack::GyroCalibrationMessage{at_rest, t_s});
  }
  void reset(const core::Pose& T, core::Seconds t_s) override {
    emit_.emit(stack::ResetMessage{T, t_s});
  }

  stack::StackOutput step(core::Seconds t_s) override {
    const ros::Time t = to_ros_time(t_s);
    rosgraph_msgs::Clock c;
    c.clock = t;
    clock_.publish(c);
    emit_.marker(t_s);
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(opts_.step_timeout_s);
    while (!(cmd_.count(t) && odom_.count(t) && status_.count(t))) {
      if (!ros::ok()) throw core::InputError("--ros: ROS was shut down during the flight");
      if (ros::WallTime::now() > until) {
        throw core::InputError(
            "--ros: thicket_flight_node did not answer the step at t = " + std::to_string(t_s) +
            " s within " + std::to_string(opts_.step_timeout_s) + " s");
      }
      queue_.callAvailable(ros::WallDuration(0.01));
    }
    stack::StackOutput out;
    out.command = cmd_.at(t);
    out.status = status_.at(t);
    estimate_ = odom_.at(t);
    // Answers of earlier steps are not needed again.
    cmd_.erase(cmd_.begin(), cmd_.upper_bound(t));
    odom_.erase(odom_.begin(), odom_.upper_bound(t));
    status_.erase(status_.begin(), status_.upper_bound(t));
    return out;
  }
  core::Pose T_world_body_estimate() const override { return estimate_; }

 private:
  void wait_for_node() {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(opts_.connect_timeout_s);
    auto connected = [&](std::string& missing) {
      for (const auto& [name, pub] : pubs_.all()) {
        if (pub.getNumSubscribers() == 0) return missing = name, false;
      }
      for (const auto& s : subs_) {
        if (s.getNumPublishers() == 0) return missing = s.getTopic(), false;
      }
      return true;
    };
    std::string missing;
    while (!connected(missing)) {
      if (ros::WallTime::now() > until) {
        throw core::InputError(
            "--ros: no thicket_flight_node on " + missing + " within " +
            std::to_string(opts_.connect_timeout_s) +
            " s (start it with _lockstep:=true and the flight's perception and pose modes)");
      }
      queue_.callAvailable(ros::WallDuration(0.05));
    }
  }

  const stack::FlightStackOptions so_;
  const RosLinkOptions opts_;
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::NodeHandle> nh_;
  Publishers pubs_;
  Emitter<Publishers> emit_{pubs_};
  ros::Publisher clock_;
  std::vector<ros::Subscriber> subs_;
  std::map<ros::Time, core::MotionCommand> cmd_;
  std::map<ros::Time, core::Pose> odom_;
  std::map<ros::Time, stack::StackStatus> status_;
  core::Pose estimate_ = core::Pose::Identity();
};

}  // namespace

std::unique_ptr<sim::StackLink> connect_flight_node(const stack::FlightStackOptions& so,
                                                    const RosLinkOptions& o) {
  return std::make_unique<RosLink>(so, o);
}

}  // namespace thicket::ros1
