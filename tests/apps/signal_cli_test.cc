// SIGINT and SIGTERM end `thicket fly` without leaving its temporary .NAME.tmp-PID@HOST folder.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "cli_run.h"
#include "thicket/core/process_tag.h"

namespace thicket::app {
namespace {

namespace fs = std::filesystem;

TEST(SignalCli, InterruptedFlightLeavesNoTemporaryFolder) {
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path out = cli::scratch_in("thicket_signal_cli", "flight");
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
  }
}

}  // namespace
}  // namespace thicket::app
