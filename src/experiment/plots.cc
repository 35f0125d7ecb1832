#include "thicket/experiment/plots.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <vector>

#ifndef THICKET_SCRIPTS_DIR
#define THICKET_SCRIPTS_DIR "scripts"
#endif

namespace thicket::experiment {
namespace {

std::string shell_quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Exit status and output (stdout and stderr) of a shell command.
std::pair<int, std::string> run(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, "cannot start a shell"};
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace

PlotOutcome plot_experiment(const std::filesystem::path& results_json) {
  const char* dir_env = std::getenv("THICKET_SCRIPTS_DIR");
  const std::filesystem::path script =
      std::filesystem::path(dir_env != nullptr ? dir_env : THICKET_SCRIPTS_DIR) /
      "plot_experiment.py";
  if (!std::filesystem::exists(script)) {
    return {false, "no plots: " + script.string() + " not found (set THICKET_SCRIPTS_DIR)"};
  }
  std::vector<std::string> candidates{"python3", "/usr/bin/python3"};
  if (const char* py = std::getenv("THICKET_PYTHON")) candidates = {py};
  std::string python, without_matplotlib;
  for (const auto& p : candidates) {
    if (run(shell_quoted(p) + " -c 'import matplotlib'").first == 0) {
      python = p;
      break;
    }
    if (without_matplotlib.empty() && run(shell_quoted(p) + " -c ''").first == 0) {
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
  const auto [code, out] = run(shell_quoted(python) + " " + shell_quoted(script.string()) + " " +
                               shell_quoted(results_json.string()));
  if (code != 0) {
    return {false, "no plots: " + script.filename().string() + " failed (exit " +
                       std::to_string(code) + "):\n" + out};
  }
  return {true, out};
}

}  // namespace thicket::experiment
