// SIGINT and SIGTERM end `thicket fly` without leaving its temporary .NAME.tmp-PID@HOST folder,
// and kill -9 of `thicket experiment` ends the plotting script it started.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "cli_run.h"
#include "thicket/core/process_tag.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;

TEST(SignalCli, InterruptedFlightLeavesNoTemporaryFolder) {
  for (const int sig : {SIGINT, SIGTERM}) {
    // Below folders that do not exist yet: they go again with the staged one.
    const fs::path made = cli::scratch_in("thicket_signal_cli", "made");
    const fs::path out = made / "below" / "flight";
    const pid_t pid = fork();
    if (pid == 0) {
      execl(THICKET_BIN, THICKET_BIN, "--quiet", "fly", "--distance", "100000", "--out",
            out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    ASSERT_GT(pid, 0);
    const fs::path tmp =
        out.parent_path() / (".flight.tmp-" + std::to_string(pid) + "@" + core::host_name());
    // Wait (bounded) until the flight has begun writing, then interrupt it.
    for (int i = 0; i < 600 && !fs::exists(tmp); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ASSERT_TRUE(fs::exists(tmp)) << "the flight never staged its folder";
    kill(pid, sig);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_FALSE(fs::exists(tmp)) << "signal " << sig << " left " << tmp;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(made)) << "signal " << sig << " left the folders made for --out";
  }
}

// True once `pid` is gone or a zombie (PID 1 of a container may never reap it).
bool ended(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string id, name, state;
  if (!(stat >> id >> name >> state)) return true;
  return state == "Z" || state == "X";
}

TEST(SignalCli, KilledExperimentEndsItsPlotter) {
  const fs::path dir = cli::scratch_dir_in("thicket_signal_cli", "plotter");
  const fs::path out = dir / "experiment", pid_file = dir / "plotter.pid";
  const std::string plan = std::string(THICKET_SOURCE_DIR) + "/config/experiments/smoke.yml";
  ASSERT_EQ(
      cli::run("--quiet experiment --no-plots --plan " + plan + " --out " + out.string()).code, 0);
  // A stand-in for python3: it has matplotlib, and its plotting never ends.
  const fs::path python = dir / "python3";
  std::ofstream(python) << "#!/bin/sh\n[ \"$1\" = -c ] && exit 0\necho $$ > " << pid_file.string()
                        << "\nexec sleep 600\n";
  fs::permissions(python, fs::perms::owner_all);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("THICKET_PYTHON", python.c_str(), 1);
    execl(THICKET_BIN, THICKET_BIN, "--quiet", "experiment", "--plan", plan.c_str(), "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  pid_t plotter = 0;
  for (int i = 0; i < 600 && plotter == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream(pid_file) >> plotter;
  }
  ASSERT_GT(plotter, 0) << "the experiment never started its plotter";
  EXPECT_FALSE(ended(plotter));
  kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  for (int i = 0; i < 100 && !ended(plotter); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(ended(plotter)) << "plotter " << plotter << " outlived its experiment";
  if (!ended(plotter)) kill(plotter, SIGKILL);
  fs::remove_all(dir);
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
