// thicket fly --bag: the flight's messages into a rosbag, in the ROS world's topics and
// lockstep markers (so that the bag plays into thicket_flight_node), with the stack's answers
// (cmd_vel, odom, status) and the truth (ground_truth/odom).
#include <rosbag/bag.h>
#include <unistd.h>

#include <filesystem>

#include "emit.h"
#include "thicket/core/errors.h"
#include "thicket_ros/ros_world.h"

namespace thicket::ros1 {

namespace {

class BagSink {
 public:
  explicit BagSink(rosbag::Bag& bag) : bag_(bag) {}
  template <class M>
  void write(const char* name, const ros::Time& t, const M& msg) {
    // A bag's times start at TIME_MIN (1 ns); the header keeps the true stamp.
    bag_.write(std::string("/") + name, std::max(t, ros::TIME_MIN), msg);
  }

 private:
  rosbag::Bag& bag_;
};

class BagRecorder : public sim::FlightRecorder {
 public:
  explicit BagRecorder(const std::string& path)
      : path_(path),
        tmp_((std::filesystem::path(path).parent_path() /
              ("." + std::filesystem::path(path).filename().string() + ".tmp-" +
               std::to_string(::getpid())))
                 .string()) {
    ros::Time::init();
    try {
      bag_.open(tmp_, rosbag::bagmode::Write);
      bag_.setCompression(rosbag::compression::LZ4);
    } catch (const rosbag::BagException& e) {
      throw core::InputError("--bag " + path + ": cannot write (" + reason(e) + ")");
    }
  }
  ~BagRecorder() override {
    if (finished_) return;
    try {
      bag_.close();
    } catch (const std::exception&) {
    }
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }

  void message(const stack::StackMessage& m) override {
    guarded([&] {
      if (const auto* step = std::get_if<stack::StepMessage>(&m)) {
        emit_.marker(step->t_s);
      } else {
        emit_.emit(m);
      }
    });
  }
  void output(const stack::StackOutput& out, const core::Pose& T) override {
    guarded([&] {
      const ros::Time t = to_ros_time(out.status.t_s);
      sink_.write(topic::kCmdVel, t, twist_msg(out.command, t));
      sink_.write(topic::kOdom, t, odometry_msg(T, t, kWorldFrame, kBodyFrame));
      diagnostic_msgs::DiagnosticArray a;
      a.header.stamp = t;
      a.status.push_back(status_msg(out.status));
      sink_.write(topic::kStatus, t, a);
    });
  }
  void truth(core::Seconds t_s, const sim::VehicleState& s) override {
    guarded([&] {
      const ros::Time t = to_ros_time(t_s);
      nav_msgs::Odometry o = odometry_msg(s.T_world_body, t, kTruthFrame, kBodyFrame);
      o.twist.twist.linear.x = s.v_world_m_s.x();
      o.twist.twist.linear.y = s.v_world_m_s.y();
      o.twist.twist.linear.z = s.v_world_m_s.z();
      sink_.write(topic::kTruth, t, o);
    });
  }
  void finish() override {
    guarded([&] { bag_.close(); });
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) throw core::InputError("--bag " + path_ + ": cannot write (" + ec.message() + ")");
    finished_ = true;
  }

 private:
  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const rosbag::BagException& e) {
      throw core::InputError("--bag " + path_ + ": cannot write (" + reason(e) + ")");
    }
  }
  // rosbag's message, naming the bag rather than its temporary.
  std::string reason(const rosbag::BagException& e) const {
    std::string m = e.what();
    for (auto at = m.find(tmp_); at != std::string::npos; at = m.find(tmp_)) {
      m.replace(at, tmp_.size(), path_);
    }
    return m;
  }

  std::string path_, tmp_;
  rosbag::Bag bag_;
  BagSink sink_{bag_};
  Emitter<BagSink> emit_{sink_};
  bool finished_ = false;
};

}  // namespace

std::unique_ptr<sim::FlightRecorder> open_bag_recorder(const std::string& path) {
  return std::make_unique<BagRecorder>(path);
}

}  // namespace thicket::ros1
