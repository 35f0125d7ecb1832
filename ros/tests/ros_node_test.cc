// thicket over ROS, headless: a roscore on a free port of 127.0.0.1 (stopped by its process
// group), thicket_flight_node, and `thicket fly --ros / --bag` as separate processes.
#include <arpa/inet.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <topic_tools/shape_shifter.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "conversions.h"
#include "support/local_port.h"
#include "thicket/core/timestamp.h"
#include "topics.h"

namespace thicket::ros1 {
namespace {

namespace fs = std::filesystem;

bool port_open(int port) {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(s);
  return ok;
}

// A process in its own group, with stdout and stderr into `log`.
pid_t spawn(const std::string& cmd, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string sh = cmd + " > '" + log.string() + "' 2>&1";
    execl("/bin/sh", "sh", "-c", sh.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  return pid;
}

int wait_exit(pid_t pid, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -1;
}

void stop(pid_t pid) {
  kill(-pid, SIGINT);
  if (wait_exit(pid, 10) == -1) ADD_FAILURE() << "process " << pid << " did not stop";
}

// roscore at the end of the program: a SIGINT that reaches it while roslaunch is still
// starting rosout (after a test of a tenth of a second) can go unanswered, so SIGTERM follows
// after 3 s (and wait_exit's SIGKILL after 3 more). The nodes under test use stop().
void stop_roscore(pid_t pid) {
  kill(-pid, SIGINT);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(-pid, SIGTERM);
  wait_exit(pid, 3);
}

// roslaunch starts rosmaster and rosout in sessions of their own: when roscore had to be
// killed they stay behind. Ends every process whose command line names a path in `dir` (their
// logs).
void stop_leftovers(const fs::path& dir) {
  for (int signal : {SIGTERM, SIGKILL}) {
    int found = 0;
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream in(entry.path() / "cmdline");
      const std::string cmd{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      const pid_t pid = std::stoi(name);
      if (pid != getpid() && cmd.find(dir.string() + "/") != std::string::npos) {
        kill(pid, signal);
        ++found;
      }
    }
    if (found == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One roscore for the whole program, in a temporary folder (ROS_HOME, logs).
class Ros : public ::testing::Environment {
 public:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("thicket_ros_test." + std::to_string(getpid()));
    fs::create_directories(dir);
    port = test::free_local_port();
    const std::string uri = "http://127.0.0.1:" + std::to_string(port);
    setenv("ROS_MASTER_URI", uri.c_str(), 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    setenv("ROS_HOME", dir.c_str(), 1);
    roscore = spawn("exec roscore -p " + std::to_string(port), dir / "roscore.log");
    for (int i = 0; i < 1200 && !port_open(port); ++i) {  // 60 s on a loaded machine
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_TRUE(port_open(port)) << slurp(dir / "roscore.log");
    int argc = 1;
    char arg0[] = "ros_tests";
    char* argv[] = {arg0, nullptr};
    ros::init(argc, argv, "thicket_ros_test", ros::init_options::NoSigintHandler);
    ros::Time::init();
  }
  void TearDown() override {
    ros::shutdown();
    if (roscore > 0) stop_roscore(roscore);
    stop_leftovers(dir);
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path dir;
  int port = 0;
  pid_t roscore = -1;
};
Ros* ros_env = static_cast<Ros*>(::testing::AddGlobalTestEnvironment(new Ros));

const std::string kThicket = THICKET_BIN;
// The node's stack has no modelled latency (time passes by itself on a vehicle): the
// in-process flights it is compared with have none either.
const std::string kNoSimLatency =
    " --set sim.latency.compute_fixed_s=0 --set sim.latency.transport_s=0";
const std::string kNode = THICKET_FLIGHT_NODE;

fs::path folder(const std::string& name) {
  const fs::path d = ros_env->dir / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(std::ifstream(dir / "summary.json"));
}

// The summary's fields that do not measure wall time.
void expect_same_flight(const nlohmann::json& a, const nlohmann::json& b) {
  const std::set<std::string> timing{"perception_ms_p50", "perception_ms_p99", "replan_ms_p50",
                                     "replan_ms_p99",     "realtime_factor",   "wall_s"};
  int compared = 0;
  for (const auto& [k, v] : a.items()) {
    if (timing.count(k)) continue;
    EXPECT_EQ(v, b.value(k, nlohmann::json())) << k;
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

TEST(RosFlight, AClosedLoopOverRosGivesTheSameSummaryAsInProcess) {
  const fs::path d = folder("closed_loop");
  const std::string flight = kNoSimLatency +
                             " fly --perception groundtruth-depth --pose flow "
                             "--distance 200 --seed 3";
  const pid_t node =
      spawn(kNode + " _lockstep:=true _perception:=depth _pose:=flow " + "__name:=node_closed_loop",
            d / "node.log");
  ASSERT_EQ(std::system((kThicket + " --quiet" + flight + " --ros --out " + (d / "ros").string() +
                         " > " + (d / "ros.log").string() + " 2>&1")
                            .c_str()),
            0)
      << slurp(d / "ros.log") << slurp(d / "node.log");
  stop(node);
  ASSERT_EQ(std::system((kThicket + " --quiet" + flight + " --out " + (d / "local").string() +
                         " > /dev/null 2>&1")
                            .c_str()),
            0);
  const auto a = summary(d / "ros"), b = summary(d / "local");
  EXPECT_GE(a["progress_m"].get<double>(), 200.0);
  EXPECT_GT(a["trees_encountered"].get<int>(), 5);
  expect_same_flight(a, b);
  // The trajectories, true and estimated positions, to the millimetre (the estimate's yaw
  // passes a quaternion: it may read -0.000 for 0.000).
  auto positions = [](const std::string& csv) {
    std::string out, line;
    std::istringstream in(csv);
    while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  const std::string ta = positions(slurp(d / "ros" / "trajectory.csv"));
  EXPECT_GT(ta.size(), 20000u);
  EXPECT_EQ(ta, positions(slurp(d / "local" / "trajectory.csv")));
}

// Plays the bag's inputs into the node in lockstep (each marker, then the node's answer) and
// returns the node's commands by stamp.
std::map<ros::Time, core::MotionCommand> play(const fs::path& bag_path) {
  ros::NodeHandle nh;
  rosbag::Bag bag(bag_path.string());
  const std::set<std::string> outputs{"/cmd_vel", "/odom", "/status", "/ground_truth/odom"};
  std::map<std::string, ros::Publisher> pubs;
  std::map<ros::Time, core::MotionCommand> commands;
  auto sub = nh.subscribe<geometry_msgs::TwistStamped>(
      topic::kCmdVel, 1000, [&](const geometry_msgs::TwistStampedConstPtr& m) {
        commands[m->header.stamp] = command_of(*m);
      });
  rosbag::View view(bag);
  for (const rosbag::MessageInstance& m : view) {
    if (outputs.count(m.getTopic()) || pubs.count(m.getTopic())) continue;
    auto s = m.instantiate<topic_tools::ShapeShifter>();
    pubs[m.getTopic()] = s->advertise(nh, m.getTopic(), 1000);
  }
  // Wait for the node on every topic, and for its cmd_vel.
  for (int i = 0; i < 600; ++i) {
    bool all = sub.getNumPublishers() > 0;
    for (auto& [name, p] : pubs) all &= p.getNumSubscribers() > 0 || name == "/points";
    if (all) break;
    ros::Duration(0.05).sleep();
  }
  // A bag orders messages of one time in no set order across topics: a step's marker may come
  // before some of its messages. Its answer is awaited before anything later is published.
  std::optional<ros::Time> pending;
  auto await = [&]() {
    for (int i = 0; i < 5000 && pending && !commands.count(*pending); ++i) {
      ros::spinOnce();
      usleep(1000);
    }
    const bool answered = !pending || commands.count(*pending);
    pending.reset();
    return answered;
  };
  for (const rosbag::MessageInstance& m : view) {
    auto it = pubs.find(m.getTopic());
    if (it == pubs.end()) continue;
    if (pending && m.getTime() > std::max(*pending, ros::TIME_MIN) && !await()) break;
    it->second.publish(m.instantiate<topic_tools::ShapeShifter>());
    if (m.getTopic() == "/sim/step") {
      const auto marker = m.instantiate<diagnostic_msgs::DiagnosticStatus>();
      pending = to_ros_time(core::from_nanoseconds(std::stoll(marker->values[0].value)));
    }
  }
  await();
  return commands;
}

TEST(RosFlight, ABagOfASeededFlightPlaysIntoTheNodeWithTheSameCommands) {
  const fs::path d = folder("bag");
  const fs::path bag = d / "flight.bag";
  ASSERT_EQ(std::system((kThicket + " --quiet" + kNoSimLatency +
                         " fly --perception groundtruth-depth --pose flow " +
                         "--distance 60 --seed 5 --bag " + bag.string() + " --out " +
                         (d / "flight").string() + " > " + (d / "fly.log").string() + " 2>&1")
                            .c_str()),
            0)
      << slurp(d / "fly.log");
  ASSERT_TRUE(fs::exists(bag));
  EXPECT_TRUE(fs::is_empty(d / "flight") == false);
  // The in-process stack's commands, as recorded.
  std::map<ros::Time, core::MotionCommand> recorded;
  std::size_t truths = 0;
  {
    rosbag::Bag b(bag.string());
    for (const auto& m : rosbag::View(b)) {
      if (m.getTopic() == "/cmd_vel") {
        const auto c = m.instantiate<geometry_msgs::TwistStamped>();
        recorded[c->header.stamp] = command_of(*c);
      }
      truths += m.getTopic() == "/ground_truth/odom";
    }
  }
  ASSERT_GT(recorded.size(), 1000u);
  EXPECT_GE(truths, recorded.size());
  const pid_t node =
      spawn(kNode + " _lockstep:=true _perception:=depth _pose:=flow " + "__name:=node_bag",
            d / "node.log");
  const auto replayed = play(bag);
  stop(node);
  ASSERT_EQ(replayed.size(), recorded.size()) << slurp(d / "node.log");
  std::size_t equal = 0, moving = 0;
  for (const auto& [t, c] : recorded) {
    const auto& r = replayed.at(t);
    equal += r.setpoint == c.setpoint && r.yaw_rate_rad_s == c.yaw_rate_rad_s;
    moving += c.setpoint.x() > 0.5;
  }
  EXPECT_EQ(equal, recorded.size());
  EXPECT_GT(moving, recorded.size() / 2);
}

TEST(RosFlight, ABagThatCannotBeWrittenIsRefusedNamingIt) {
  const fs::path d = folder("bad_bag");
  const fs::path bag = d / "no_such_folder" / "flight.bag";
  const int rc =
      std::system((kThicket + " --quiet fly --distance 5 --bag " + bag.string() + " --out " +
                   (d / "flight").string() + " > " + (d / "fly.log").string() + " 2>&1")
                      .c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string log = slurp(d / "fly.log");
  EXPECT_NE(log.find("--bag " + bag.string() + ": cannot write"), std::string::npos) << log;
  EXPECT_EQ(log.find(".tmp-"), std::string::npos) << log;  // never the temporary's name
  EXPECT_FALSE(fs::exists(d / "flight" / "summary.json"));
}

TEST(RosFlight, OnAVehicleMissingInputsAreNamedAndTheCommandHolds) {
  const fs::path d = folder("missing_inputs");
  const pid_t node =
      spawn(kNode + " _perception:=points _pose:=external __name:=node_vehicle", d / "node.log");
  ros::NodeHandle nh;
  std::optional<diagnostic_msgs::DiagnosticStatus> last;
  std::optional<core::MotionCommand> cmd;
  auto status = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      topic::kStatus, 10, [&](const diagnostic_msgs::DiagnosticArrayConstPtr& m) {
        if (!m->status.empty()) last = m->status[0];
      });
  auto cmds = nh.subscribe<geometry_msgs::TwistStamped>(
      topic::kCmdVel, 10,
      [&](const geometry_msgs::TwistStampedConstPtr& m) { cmd = command_of(*m); });
  // The node steps on its timer (ROS time, 50 Hz) with nothing to go on.
  for (int i = 0; i < 600 && !(last && cmd); ++i) ros::spinOnce(), usleep(20000);
  stop(node);
  ASSERT_TRUE(last && cmd) << slurp(d / "node.log");
  std::map<std::string, std::string> v;
  for (const auto& p : last->values) v[p.key] = p.value;
  EXPECT_NE(v["missing"].find("imu"), std::string::npos) << v["missing"];
  EXPECT_NE(v["missing"].find("range"), std::string::npos) << v["missing"];
  EXPECT_EQ(v["action_name"], "hold");  // no perception and no pose: hover, no yaw
  EXPECT_EQ(last->level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_EQ(cmd->setpoint.head<2>().norm(), 0.0);
  EXPECT_EQ(cmd->yaw_rate_rad_s, 0.0);
}

// The launch files parse, with their arguments reaching the node's parameters and remaps.
TEST(RosLaunch, BothLaunchFilesResolveTheirArguments) {
  const fs::path d = folder("launch");
  // The output of `roslaunch ARGS` (in the package path), which must exit 0.
  const auto roslaunch = [&](const std::string& args, const std::string& name) {
    const fs::path out = d / name;
    const std::string env = std::string("ROS_PACKAGE_PATH=") + THICKET_ROS_PACKAGE_PATH + " ";
    const int code =
        std::system((env + "roslaunch " + args + " > " + out.string() + " 2>&1").c_str());
    EXPECT_EQ(code, 0) << slurp(out);
    return slurp(out);
  };
  const std::string sim = roslaunch(
      "--dump-params thicket_ros sim_flight.launch perception:=monocular pose:=groundtruth",
      "sim.txt");
  EXPECT_NE(sim.find("/thicket_flight_node/lockstep: true"), std::string::npos) << sim;
  EXPECT_NE(sim.find("/thicket_flight_node/perception: monocular"), std::string::npos) << sim;
  EXPECT_NE(sim.find("/thicket_flight_node/pose: external"), std::string::npos) << sim;
  EXPECT_NE(sim.find("/use_sim_time: true"), std::string::npos) << sim;
  const std::string vehicle = roslaunch(
      "--args thicket_flight_node thicket_ros flight.launch "
      "cmd_vel:=/mavros/setpoint_velocity/cmd_vel front:=/usb_cam",
      "vehicle.txt");
  EXPECT_NE(vehicle.find("cmd_vel:=/mavros/setpoint_velocity/cmd_vel"), std::string::npos)
      << vehicle;
  EXPECT_NE(vehicle.find("front/image_raw:=/usb_cam/image_raw"), std::string::npos) << vehicle;
}

TEST(RosFlight, ABadConfigKeyEndsTheNodeNamingKeyAndFile) {
  const fs::path d = folder("bad_config");
  std::ofstream(d / "node.yml") << "stack:\n  perception_rate_hz: 5\n  altitud:\n    height_m: 2\n";
  const pid_t node = spawn(kNode + " _perception:=depth _config:=" + (d / "node.yml").string() +
                               " __name:=node_bad_config",
                           d / "node.log");
  EXPECT_EQ(wait_exit(node, 60), 2);
  const std::string log = slurp(d / "node.log");
  EXPECT_NE(log.find("stack.altitud"), std::string::npos) << log;
  EXPECT_NE(log.find("node.yml"), std::string::npos) << log;
}

TEST(RosFlight, ACameraThatCannotFitEndsTheNodeNamingTheTopic) {
  const fs::path d = folder("bad_camera");
  const pid_t node =
      spawn(kNode + " _perception:=points _pose:=flow __name:=node_bad_camera", d / "node.log");
  ros::NodeHandle nh;
  auto info = nh.advertise<sensor_msgs::CameraInfo>(topic::kDownInfo, 10);
  auto image = nh.advertise<sensor_msgs::Image>(topic::kDownImage, 10);
  for (int i = 0; i < 600 && (info.getNumSubscribers() == 0 || image.getNumSubscribers() == 0);
       ++i) {
    ros::Duration(0.05).sleep();
  }
  // A 20-degree camera where the odometry expects its 75-degree downward camera.
  const ros::Time t = to_ros_time(1.0);
  info.publish(camera_info_msg(core::intrinsics_from_fov(320, 240, 20.0), t, kDownFrame));
  image.publish(image_msg(cv::Mat(240, 320, CV_8UC1, cv::Scalar(90)), t, kDownFrame));
  EXPECT_EQ(wait_exit(node, 60), 2);
  const std::string log = slurp(d / "node.log");
  EXPECT_NE(log.find("down/camera_info"), std::string::npos) << log;
  EXPECT_NE(log.find("does not see all"), std::string::npos) << log;
}

}  // namespace
}  // namespace thicket::ros1
