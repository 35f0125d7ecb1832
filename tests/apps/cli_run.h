// Helpers of the command-line tests: run the real `thicket` binary (THICKET_BIN) and make
// fresh scratch paths.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

// Each test file keeps its helpers (scratch, write, kSmoke, ...) under the same names in
// namespace THICKET_UNITY_ID inside its anonymous namespace: in a unity build CMake defines it
// per file (UNITY_BUILD_UNIQUE_ID), else one name serves.
#ifndef THICKET_UNITY_ID
#define THICKET_UNITY_ID file
#endif

namespace thicket::app::cli {

struct Outcome {
  int code;            // exit status
  std::string output;  // stdout and stderr
};

// `thicket args` in the working folder `dir` (the shell's own when empty).
inline Outcome run_in(const std::filesystem::path& dir, const std::string& args) {
  const std::string cd = dir.empty() ? "" : "cd '" + dir.string() + "' && ";
  const std::string cmd = cd + std::string(THICKET_BIN) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

inline Outcome run(const std::string& args) { return run_in({}, args); }

// The JSON file at p (throws when it is missing or does not parse).
inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return nlohmann::json::parse(in);
}

// temp/<suite>/<name>, removed if present, its parent created.
inline std::filesystem::path scratch_in(const std::string& suite, const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / suite / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p.parent_path());
  return p;
}

// temp/<suite>/<name> as a fresh, empty folder.
inline std::filesystem::path scratch_dir_in(const std::string& suite, const std::string& name) {
  const std::filesystem::path p = scratch_in(suite, name);
  std::filesystem::create_directories(p);
  return p;
}

// Whether `thicket experiment` printed that it drew no plots because this machine lacks
// python3 or matplotlib (a failing plot script is not that: its plots are then missing).
inline bool plots_unavailable_here(const std::string& output) {
  return output.find("no plots: python3 not found") != std::string::npos ||
         output.find("no plots: matplotlib is missing") != std::string::npos;
}

}  // namespace thicket::app::cli
