#include "flight_node.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Path.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "conversions.h"
#include "thicket/core/errors.h"
#include "thicket/core/statistics.h"
#include "thicket/core/timestamp.h"

namespace thicket::ros1 {

namespace {

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

core::PinholeIntrinsics intrinsics_of(const sensor_msgs::CameraInfo& info) {
  core::PinholeIntrinsics k;
  k.width_px = static_cast<int>(info.width);
  k.height_px = static_cast<int>(info.height);
  k.fx_px = info.K[0];
  k.fy_px = info.K[4];
  k.cx_px = info.K[2];
  k.cy_px = info.K[5];
  return k;
}

template <class E>
E choice(const ros::NodeHandle& pnh, const std::string& name, const std::string& fallback,
         const std::vector<std::pair<std::string, E>>& choices) {
  std::string v;
  pnh.param<std::string>(name, v, fallback);
  std::string names;
  for (const auto& [n, e] : choices) {
    if (n == v) return e;
    names += (names.empty() ? "" : ", ") + n;
  }
  throw core::InputError("~" + name + ": '" + v + "' is not one of " + names);
}

}  // namespace

FlightNodeOptions read_node_options(const ros::NodeHandle& pnh) {
  FlightNodeOptions o;
  pnh.param<std::string>("config", o.config_path, "");
  pnh.param<std::string>("model", o.model_path, "");
  o.perception = choice<stack::PerceptionMode>(pnh, "perception", "monocular",
                                               {{"monocular", stack::PerceptionMode::kMonocular},
                                                {"depth", stack::PerceptionMode::kDepthImage},
                                                {"points", stack::PerceptionMode::kPoints}});
  o.pose = choice<stack::PoseSource>(
      pnh, "pose", "flow",
      {{"flow", stack::PoseSource::kFlowOdometry}, {"external", stack::PoseSource::kExternal}});
  pnh.param("multiple_predictions", o.multiple_predictions, true);
  pnh.param("lockstep", o.lockstep, false);
  pnh.param("control_rate_hz", o.control_rate_hz, 50.0);
  pnh.param("input_timeout_s", o.input_timeout_s, 0.5);
  if (!(o.control_rate_hz >= 5 && o.control_rate_hz <= 1000)) {
    throw core::InputError("~control_rate_hz: must be in [5, 1000]");
  }
  if (!(o.input_timeout_s > 0)) throw core::InputError("~input_timeout_s: must be > 0");
  return o;
}

FlightNode::FlightNode(ros::NodeHandle& nh, const FlightNodeOptions& o)
    : opts_(o),
      config_(stack::load_vehicle_config(o.config_path)),
      front_{topic::kFrontImage, topic::kFrontInfo, core::PinholeCamera(config_.front_camera)},
      down_{topic::kDownImage, topic::kDownInfo, core::PinholeCamera(config_.down_camera)},
      depth_{topic::kDepth, topic::kDepthInfo, core::PinholeCamera(config_.front_camera)} {
  stack::VehicleConfig vehicle = config_;
  vehicle.stack.multiple_predictions = o.multiple_predictions;
  if (o.perception == stack::PerceptionMode::kMonocular &&
      (o.model_path.empty() || !std::filesystem::is_regular_file(o.model_path))) {
    throw core::InputError("~model: " + (o.model_path.empty() ? "not set" : o.model_path) +
                           ": monocular perception needs a depth model file (thicket depth "
                           "train)");
  }
  stack_ = stack::make_flight_stack(vehicle, o.perception, o.pose, o.model_path);

  const int q = 1000;  // lockstep never drops; a vehicle's images are small and few
  auto sub_image = [&](Camera& c) {
    subs_.push_back(nh.subscribe<sensor_msgs::Image>(
        c.image_topic, q, [this, &c](const sensor_msgs::ImageConstPtr& m) { on_image(c, m); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    subs_.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
        c.info_topic, q, [this, &c](const sensor_msgs::CameraInfoConstPtr& m) { on_info(c, m); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  };
  subs_.push_back(nh.subscribe<sensor_msgs::Imu>(topic::kImu, q, [this](const auto& m) {
    guard([&] {
      count(topic::kImu);
      last_imu_wall_s_ = wall_s();
      inbox_.add(imu_of(*m));
    });
  }));
  subs_.push_back(nh.subscribe<sensor_msgs::Range>(topic::kRange, q, [this](const auto& m) {
    guard([&] {
      count(topic::kRange);
      last_range_wall_s_ = wall_s();
      inbox_.add(range_of(*m));
    });
  }));
  if (o.pose == stack::PoseSource::kFlowOdometry) sub_image(down_);
  if (o.pose == stack::PoseSource::kExternal) {
    subs_.push_back(nh.subscribe<nav_msgs::Odometry>(topic::kOdomIn, q, [this](const auto& m) {
      guard([&] {
        count(topic::kOdomIn);
        inbox_.add(core::PoseReading{from_ros_time(m->header.stamp), pose_of(m->pose.pose)});
      });
    }));
  }
  if (o.perception == stack::PerceptionMode::kMonocular) sub_image(front_);
  if (o.perception == stack::PerceptionMode::kDepthImage) sub_image(depth_);
  if (o.perception == stack::PerceptionMode::kPoints) {
    subs_.push_back(
        nh.subscribe<sensor_msgs::PointCloud2>(topic::kPoints, q, [this](const auto& m) {
          guard([&] {
            count(topic::kPoints);
            perceived_arrival_wall_s_ = wall_s();
            inbox_.add(points_of(*m));
          });
        }));
  }
  subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(topic::kGoal, q, [this](const auto& m) {
    guard([&] {
      count(topic::kGoal);
      const core::Pose T = pose_of(m->pose);
      stack::GoalMessage g;
      g.goal.origin_local = T.translation();
      g.goal.direction_local = T.linear().col(0);
      g.t_s = from_ros_time(m->header.stamp);
      inbox_.add(g);
    });
  }));
  subs_.push_back(nh.subscribe<geometry_msgs::PoseStamped>(topic::kReset, q, [this](const auto& m) {
    guard([&] {
      count(topic::kReset);
      inbox_.add(stack::ResetMessage{pose_of(m->pose), from_ros_time(m->header.stamp)});
    });
  }));
  subs_.push_back(nh.subscribe<sensor_msgs::Imu>(topic::kImuAtRest, q, [this](const auto& m) {
    guard([&] {
      count(topic::kImuAtRest);
      at_rest_.push_back(imu_of(*m));
      at_rest_t_s_ = from_ros_time(m->header.stamp);
    });
  }));
  if (o.lockstep) {
    subs_.push_back(nh.subscribe<diagnostic_msgs::DiagnosticStatus>(
        topic::kStep, q, [this](const auto& m) { guard([&] { on_step_marker(m); }); }));
  } else {
    timer_ = nh.createTimer(ros::Duration(1.0 / o.control_rate_hz), &FlightNode::on_timer, this);
  }
  cmd_pub_ = nh.advertise<geometry_msgs::TwistStamped>(topic::kCmdVel, q);
  odom_pub_ = nh.advertise<nav_msgs::Odometry>(topic::kOdom, q);
  plan_pub_ = nh.advertise<nav_msgs::Path>(topic::kPlan, 10);
  library_pub_ = nh.advertise<visualization_msgs::MarkerArray>(topic::kLibrary, 2);
  status_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>(topic::kStatus, q);
}

void FlightNode::guard(const std::function<void()>& f) {
  if (fatal_) return;
  try {
    f();
    if (opts_.lockstep) try_lockstep();
  } catch (const std::exception& e) {  // bad input (core::InputError) or a malformed message
    fatal_ = e.what();
    ROS_FATAL("thicket_flight_node: %s", e.what());
    ros::shutdown();
  }
}

void FlightNode::on_image(Camera& c, const sensor_msgs::ImageConstPtr& m) {
  guard([&] {
    count(c.image_topic);
    c.images.push_back({m, wall_s()});
    pair(c, !opts_.lockstep);
  });
}

void FlightNode::on_info(Camera& c, const sensor_msgs::CameraInfoConstPtr& m) {
  guard([&] {
    count(c.info_topic);
    c.infos.push_back(m);
    pair(c, !opts_.lockstep);
  });
}

// Images meet the camera_info of their stamp (or, on a vehicle, the latest one).
void FlightNode::pair(Camera& c, bool use_latest_info) {
  while (!c.images.empty()) {
    const auto& img = c.images.front();
    sensor_msgs::CameraInfoConstPtr info;
    for (const auto& i : c.infos) {
      if (i->header.stamp == img.image->header.stamp) info = i;
    }
    if (!info && use_latest_info && !c.infos.empty()) info = c.infos.back();
    if (!info) return;
    const core::Seconds t = from_ros_time(img.image->header.stamp);
    if (&c == &depth_) {
      core::DepthFrame f;
      f.t_s = t;
      f.depth_m = image_of(*img.image, true, c.image_topic);
      f.intrinsics = intrinsics_of(*info);
      f.T_body_camera = c.model.T_body_camera();
      if (f.depth_m.cols != f.intrinsics.width_px || f.depth_m.rows != f.intrinsics.height_px) {
        throw core::InputError(std::string(c.info_topic) + ": its size is not the depth image's");
      }
      inbox_.add(f);
    } else {
      if (!c.fit || !c.fit->made_for(*info))
        c.fit.emplace(*info, c.model.intrinsics(), c.info_topic);
      const cv::Mat image = c.fit->apply(image_of(*img.image, false, c.image_topic));
      const core::CameraFrame f = core::camera_frame(c.model, t, image);
      if (&c == &front_) {
        inbox_.add(stack::FrontFrameMessage{f});
      } else {
        inbox_.add(stack::DownFrameMessage{f});
      }
    }
    if (&c != &down_) perceived_arrival_wall_s_ = img.arrival_wall_s;
    c.last_wall_s = img.arrival_wall_s;
    c.images.pop_front();
    // Keep the infos a waiting image may still need, and the latest.
    while (c.infos.size() > 1 && (c.images.empty() || c.infos.front()->header.stamp <
                                                          c.images.front().image->header.stamp)) {
      c.infos.pop_front();
    }
  }
}

void FlightNode::on_step_marker(const diagnostic_msgs::DiagnosticStatusConstPtr& m) {
  std::optional<core::Seconds> t;
  TopicCounts counts;
  for (const auto& p : m->values) {
    if (p.key == "t_ns") {
      t = core::from_nanoseconds(std::stoll(p.value));
    } else {
      counts[p.key] = std::stoull(p.value);
    }
  }
  if (!t) throw core::InputError(std::string(topic::kStep) + ": a marker without t_ns");
  markers_.emplace_back(*t, std::move(counts));
}

void FlightNode::try_lockstep() {
  while (!markers_.empty()) {
    for (const auto& [name, n] : markers_.front().second) {
      if (received_[name] < n) return;
    }
    for (Camera* c : {&front_, &down_, &depth_}) pair(*c, true);
    step(markers_.front().first);
    markers_.pop_front();
  }
}

void FlightNode::on_timer(const ros::TimerEvent&) {
  guard([&] {
    for (Camera* c : {&front_, &down_, &depth_}) pair(*c, true);
    step(from_ros_time(ros::Time::now()));
  });
}

void FlightNode::step(core::Seconds t_s) {
  if (!at_rest_.empty()) {
    inbox_.add(stack::GyroCalibrationMessage{at_rest_, at_rest_t_s_});
    at_rest_.clear();
  }
  const double t0 = wall_s();
  const stack::StackOutput out = inbox_.step(t_s, *stack_);
  step_ms_ = 1e3 * (wall_s() - t0);
  ++steps_;
  publish(out, to_ros_time(t_s));
}

void FlightNode::publish(const stack::StackOutput& out, const ros::Time& stamp) {
  const double now = wall_s();
  cmd_pub_.publish(twist_msg(out.command, stamp));
  odom_pub_.publish(
      odometry_msg(stack_->T_world_body(out.status.t_s), stamp, kWorldFrame, kBodyFrame));

  diagnostic_msgs::DiagnosticArray status;
  status.header.stamp = stamp;
  status.status.push_back(status_msg(out.status));
  auto& d = status.status.back();
  // Inputs not heard from within input_timeout_s of wall time (a vehicle's view; in lockstep
  // the simulator's clock runs at its own pace, so only inputs never heard from are named).
  std::string missing, stale;
  auto check = [&](const char* name, double last_wall_s, bool needed) {
    if (!needed) return;
    if (last_wall_s < 0) {
      missing += std::string(missing.empty() ? "" : " ") + name;
    } else if (!opts_.lockstep && now - last_wall_s > opts_.input_timeout_s) {
      stale += std::string(stale.empty() ? "" : " ") + name;
    }
  };
  check(topic::kImu, last_imu_wall_s_, true);
  check(topic::kRange, last_range_wall_s_, true);
  check(topic::kDownImage, down_.last_wall_s, opts_.pose == stack::PoseSource::kFlowOdometry);
  check(topic::kFrontImage, front_.last_wall_s,
        opts_.perception == stack::PerceptionMode::kMonocular);
  check(topic::kDepth, depth_.last_wall_s, opts_.perception == stack::PerceptionMode::kDepthImage);
  d.values.push_back(key_value("missing", missing));
  d.values.push_back(key_value("stale", stale));
  if (!missing.empty() || !stale.empty()) {
    d.level = std::max<std::uint8_t>(d.level, diagnostic_msgs::DiagnosticStatus::WARN);
    d.message += "; inputs missing [" + missing + "] stale [" + stale + "]";
  }
  status_pub_.publish(status);
  if (out.status.perceived && perceived_arrival_wall_s_) {
    frame_to_command_ms_.push_back(1e3 * (wall_s() - *perceived_arrival_wall_s_));
    perceived_step_ms_.push_back(step_ms_);
  }

  if (!out.status.replanned) return;
  const planning::PlanResult& plan = stack_->last_plan();
  nav_msgs::Path path;
  path.header.stamp = stamp;
  path.header.frame_id = kWorldFrame;
  for (const auto& p : plan.path_local) {
    geometry_msgs::PoseStamped ps;
    ps.header = path.header;
    ps.pose.position.x = p.x(), ps.pose.position.y = p.y(), ps.pose.position.z = p.z();
    ps.pose.orientation.w = 1;
    path.poses.push_back(ps);
  }
  plan_pub_.publish(path);
  if (library_pub_.getNumSubscribers() == 0 || plan.scores.size() != stack_->library().size())
    return;
  visualization_msgs::MarkerArray fan;
  double lo = 1e300, hi = -1e300;
  for (const auto& s : plan.scores) {
    if (!s.in_collision) lo = std::min(lo, s.total), hi = std::max(hi, s.total);
  }
  for (std::size_t i = 0; i < stack_->library().size(); ++i) {
    visualization_msgs::Marker m;
    m.header = path.header;
    m.ns = "library";
    m.id = static_cast<int>(i);
    m.type = visualization_msgs::Marker::LINE_STRIP;
    m.pose.orientation.w = 1;
    m.scale.x = static_cast<int>(i) == plan.best ? 0.06 : 0.02;
    const auto& s = plan.scores[i];
    const double good = s.in_collision || hi <= lo ? 0.0 : 1.0 - (s.total - lo) / (hi - lo);
    m.color.a = 1.0f;
    m.color.r = s.in_collision ? 1.0f : static_cast<float>(1.0 - good);
    m.color.g = s.in_collision ? 0.0f : static_cast<float>(good);
    for (const auto& q : stack_->library()[i].resample(0.5)) {
      const core::Vec3 w = plan.T_local_start * q;
      geometry_msgs::Point p;
      p.x = w.x(), p.y = w.y(), p.z = w.z();
      m.points.push_back(p);
    }
    fan.markers.push_back(m);
  }
  library_pub_.publish(fan);
}

std::string FlightNode::latency_report() const {
  if (frame_to_command_ms_.empty()) return "no perception input was used";
  std::vector<double> over;
  for (std::size_t i = 0; i < frame_to_command_ms_.size(); ++i) {
    over.push_back(frame_to_command_ms_[i] - perceived_step_ms_[i]);
  }
  char b[320];
  std::snprintf(b, sizeof b,
                "%zu perception inputs: arrival to command p50 %.2f ms, p99 %.2f ms; the stack's "
                "own step p50 %.2f ms, p99 %.2f ms; the node's addition per input p50 %.2f ms, "
                "p99 %.2f ms",
                frame_to_command_ms_.size(), core::quantile(frame_to_command_ms_, 0.5),
                core::quantile(frame_to_command_ms_, 0.99), core::quantile(perceived_step_ms_, 0.5),
                core::quantile(perceived_step_ms_, 0.99), core::quantile(over, 0.5),
                core::quantile(over, 0.99));
  return b;
}

}  // namespace thicket::ros1
