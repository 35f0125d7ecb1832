// Issue 19: a disk that fills up. Each command runs with its files capped by RLIMIT_FSIZE (what
// a full disk does to a write, without root): it exits 2 naming the file it could not write and
// leaves nothing behind, neither a short output nor a hidden temporary; run again with room,
// it succeeds.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <set>
#include <string>

#include "cli_run.h"
#include "thicket/core/flow_io.h"
#include "thicket/core/image_io.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;
using cli::Outcome;

// `thicket <args>` with every file it writes capped at `max_file_bytes`.
Outcome run_capped(const std::string& args, rlim_t max_file_bytes) {
  int fds[2];
  if (pipe(fds) != 0) return {-1, "no pipe"};
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit cap{max_file_bytes, max_file_bytes};
    setrlimit(RLIMIT_FSIZE, &cap);
    std::signal(SIGXFSZ, SIG_IGN);  // a write past the cap fails with EFBIG instead
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    const std::string cmd = std::string(THICKET_BIN) + " --quiet " + args;
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  std::array<char, 4096> buf{};
  for (ssize_t n; (n = read(fds[0], buf.data(), buf.size())) > 0;) out.append(buf.data(), n);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

struct Inputs {
  fs::path dir, left, right, calib, flow_gt, prev, next, stems, plan;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    i.dir = cli::scratch_dir_in("thicket_full_disk_cli", "inputs");
    cv::Mat wide(48, 68, CV_8UC3);
    cv::RNG rng(3);
    rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
    i.left = i.dir / "left.png", i.right = i.dir / "right.png";
    core::write_image(i.left.string(), wide.colRange(0, 64));
    core::write_image(i.right.string(), wide.colRange(4, 68));
    i.prev = i.left, i.next = i.right;
    i.calib = i.dir / "calib.txt";
    std::ofstream(i.calib) << "cam0=[50 0 32; 0 50 24; 0 0 1]\ndoffs=0\nbaseline=100\nwidth=64\n"
                              "height=48\nndisp=16\n";
    i.flow_gt = i.dir / "gt.flo";
    core::write_flo(i.flow_gt.string(), cv::Mat(48, 64, CV_32FC2, cv::Scalar(4.0f, 0.0f)));
    i.stems = i.dir / "stems.csv";
    std::ofstream(i.stems) << "x_m,y_m,dbh_m\n6,0,0.3\n9,1.5,0.4\n";
    i.plan = i.dir / "plan.yml";
    std::ofstream(i.plan) << "name: t\nseeds: 1\nsettings: {sim.flight.distance_m: 5}\n"
                             "conditions:\n  - {name: a, perception: known-obstacles}\n";
    return i;
  }();
  return in;
}

// `args` (with OUT standing for a fresh output path in an empty folder) fails under each cap
// (1 byte, and one that its first file fits in) with exit 2 and a write failure naming the
// output, leaves that folder empty, then succeeds without a cap.
void expect_clean_failure(const std::string& name, const std::string& args, rlim_t second_cap) {
  const fs::path room = cli::scratch_dir_in("thicket_full_disk_cli", name);
  const fs::path out = room / "out";
  std::string cmd = args;
  cmd.replace(cmd.find("OUT"), 3, out.string());
  for (const rlim_t cap : {rlim_t{1}, second_cap}) {
    const Outcome r = run_capped(cmd, cap);
    EXPECT_EQ(r.code, 2) << name << " cap " << cap << "\n" << r.output;
    EXPECT_NE(r.output.find("write failed"), std::string::npos) << name << "\n" << r.output;
    EXPECT_NE(r.output.find(out.string()), std::string::npos) << name << "\n" << r.output;
    EXPECT_EQ(r.output.find(".tmp-"), std::string::npos) << name << "\n" << r.output;
    EXPECT_TRUE(names_in(room).empty())
        << name << " cap " << cap << " left " << *names_in(room).begin();
  }
  const Outcome ok = run_capped(cmd, RLIM_INFINITY);
  EXPECT_EQ(ok.code, 0) << name << "\n" << ok.output;
  EXPECT_TRUE(fs::exists(out)) << name;
}

TEST(FullDiskCli, StereoAndItsEvalLeaveNothing) {
  const Inputs& in = inputs();
  expect_clean_failure("stereo",
                       "stereo --left " + in.left.string() + " --right " + in.right.string() +
                           " --calib " + in.calib.string() + " --out OUT",
                       4096);
  const fs::path pair = cli::scratch_in("thicket_full_disk_cli", "stereo_pair");
  ASSERT_EQ(run_capped("stereo --left " + in.left.string() + " --right " + in.right.string() +
                           " --calib " + in.calib.string() + " --out " + pair.string(),
                       RLIM_INFINITY)
                .code,
            0);
  const fs::path disparity = pair / "disparity.pfm";
  expect_clean_failure("stereo_eval",
                       "stereo eval --disparity " + disparity.string() + " --gt " +
                           disparity.string() + " --out OUT",
                       64);
}

TEST(FullDiskCli, FlowEvalRenderAndLibraryLeaveNothing) {
  const Inputs& in = inputs();
  expect_clean_failure("flow_eval",
                       "flow eval --prev " + in.prev.string() + " --next " + in.next.string() +
                           " --gt " + in.flow_gt.string() + " --out OUT",
                       64);
  expect_clean_failure("render", "render --stem-map " + in.stems.string() + " --out OUT", 4096);
  expect_clean_failure("library", "library build --candidates 81 --select 5 --length-m 3 --out OUT",
                       1024);
}

TEST(FullDiskCli, OdometryEvalLeavesNothing) {
  expect_clean_failure("odometry", "--out OUT odometry eval --seconds 0.5", 4096);
}

// The reported case: a full disk left a 0-byte condition.json, and every later run was refused
// as "flown with another condition".
TEST(FullDiskCli, ExperimentFailsCleanlyAndRunsAgainWithRoom) {
  expect_clean_failure(
      "experiment", "experiment --no-plots --plan " + inputs().plan.string() + " --out OUT", 4096);
}

TEST(FullDiskCli, FlyAndWorldLeaveNothing) {
  expect_clean_failure("fly", "fly --distance 5 --out OUT", 4096);
  expect_clean_failure("world_show",
                       "world show --stem-map " + inputs().stems.string() + " --out OUT", 64);
}

TEST(FullDiskCli, FeaturesTimeLeavesTheDataSetAsItWas) {
  const fs::path data = cli::scratch_in("thicket_full_disk_cli", "data");
  ASSERT_EQ(cli::run("--quiet --seed 4 --set sim.dataset.frames_per_world=2 dataset generate "
                     "--frames 2 --out " +
                     data.string())
                .code,
            0);
  const std::set<std::string> before = names_in(data);
  for (const rlim_t cap : {rlim_t{1}, rlim_t{64}}) {
    const Outcome r = run_capped("features time --data " + data.string() + " --frames 1", cap);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("costs.json: write failed"), std::string::npos) << r.output;
    EXPECT_EQ(names_in(data), before);
  }
  EXPECT_EQ(run_capped("features time --data " + data.string() + " --frames 1", RLIM_INFINITY).code,
            0);
  EXPECT_TRUE(fs::exists(data / "costs.json"));
  // Generating a data set and training on it fail as cleanly.
  expect_clean_failure("dataset",
                       "--seed 4 --set sim.dataset.frames_per_world=2 dataset generate "
                       "--frames 2 --out OUT",
                       4096);
  expect_clean_failure("depth_train", "depth train --data " + data.string() + " --out OUT", 4096);
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
