#include "thicket/experiment/plots.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#ifndef THICKET_SCRIPTS_DIR
#define THICKET_SCRIPTS_DIR "scripts"
#endif

namespace thicket::experiment {
namespace {

// Exit status and output (stdout and stderr) of a program, run without a shell in this
// process's group and ended (SIGTERM) when this process ends, even by kill -9.
std::pair<int, std::string> run(const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe(fds) != 0) return {-1, "cannot make a pipe"};
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return {-1, "cannot start " + argv[0]};
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent ended before prctl
    sigset_t none;  // the parent blocks SIGINT and SIGTERM (core::clean_up_on_signals)
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string out;
  std::array<char, 4096> buf{};
  for (ssize_t n; (n = ::read(fds[0], buf.data(), buf.size())) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    out.append(buf.data(), static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// THICKET_SCRIPTS_DIR from the environment; else the source tree the build was made from;
// else share/thicket/scripts beside an installed binary (bin/thicket).
std::filesystem::path plot_script() {
  namespace fs = std::filesystem;
  const std::string name = "plot_experiment.py";
  if (const char* dir = std::getenv("THICKET_SCRIPTS_DIR")) return fs::path(dir) / name;
  const fs::path built = fs::path(THICKET_SCRIPTS_DIR) / name;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (fs::exists(built) || ec) return built;
  const fs::path installed = exe.parent_path().parent_path() / "share/thicket/scripts" / name;
  return fs::exists(installed) ? installed : built;
}

}  // namespace

PlotOutcome plot_experiment(const std::filesystem::path& results_json) {
  const std::filesystem::path script = plot_script();
  if (!std::filesystem::exists(script)) {
    return {false, "no plots: " + script.string() + " not found (set THICKET_SCRIPTS_DIR)"};
  }
  std::vector<std::string> candidates{"python3", "/usr/bin/python3"};
  if (const char* py = std::getenv("THICKET_PYTHON")) candidates = {py};
  std::string python, without_matplotlib;
  for (const auto& p : candidates) {
    if (run({p, "-c", "import matplotlib"}).first == 0) {
      python = p;
      break;
    }
    if (without_matplotlib.empty() && run({p, "-c", ""}).first == 0) {
      without_matplotlib = p;
    }
  }
  if (python.empty()) {
    return {false, without_matplotlib.empty()
                       ? "no plots: python3 not found (install python3 and python3-matplotlib: "
                         "scripts/install-deps.sh; or set THICKET_PYTHON)"
                       : "no plots: matplotlib is missing for " + without_matplotlib +
                             " (install python3-matplotlib: scripts/install-deps.sh; or set "
                             "THICKET_PYTHON to a python3 that has it)"};
  }
  const auto [code, out] = run({python, script.string(), results_json.string()});
  if (code != 0) {
    return {false, "no plots: " + script.filename().string() + " failed (exit " +
                       std::to_string(code) + "):\n" + out};
  }
  return {true, out};
}

}  // namespace thicket::experiment
