// Every header and source of a module includes only the modules the house plan lets it use
// (../shared/DESIGN.md, "Modules and who may use whom"); CMake links along the same table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::set<std::string>>& allowed() {
  static const std::map<std::string, std::set<std::string>> table{
      {"core", {}},
      {"perception", {"core"}},
      {"odometry", {"core"}},
      {"planning", {"core"}},
      {"control", {"core"}},
      {"stack", {"core", "perception", "odometry", "planning", "control"}},
      {"world", {"core"}},
      {"render", {"core", "world"}},
      {"sim",
       {"core", "world", "render", "perception", "odometry", "planning", "control", "stack"}},
      {"experiment",
       {"core", "world", "render", "perception", "odometry", "planning", "control", "stack",
        "sim"}},
      // The ROS adapter: the stack, the components it is built from (a node loads the library
      // and the depth model it takes), and sim for the simulator's side; never world/render.
      {"ros", {"core", "perception", "odometry", "planning", "control", "stack", "sim"}},
  };
  return table;
}

// (file, included module) pairs the table forbids, for one module's folders.
std::vector<std::string> violations(const std::string& module) {
  const fs::path root(THICKET_SOURCE_DIR);
  const std::regex include_re(R"re(#include\s+"thicket/([a-z_]+)/)re");
  std::vector<std::string> out;
  const std::vector<fs::path> dirs =
      module == "ros" ? std::vector<fs::path>{root / "ros"}
                      : std::vector<fs::path>{root / "include" / "thicket" / module,
                                              root / "src" / module};
  for (const fs::path& dir : dirs) {
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line)) {
        std::smatch m;
        if (!std::regex_search(line, m, include_re)) continue;
        const std::string used = m[1];
        if (used != module && !allowed().at(module).contains(used)) {
          out.push_back(entry.path().lexically_relative(root).string() + " includes " + used);
        }
      }
    }
  }
  return out;
}

TEST(ModuleIncludes, EveryModuleIncludesOnlyWhatTheTableAllows) {
  for (const auto& [module, deps] : allowed()) {
    for (const auto& v : violations(module)) ADD_FAILURE() << v;
  }
}

TEST(ModuleIncludes, EveryModuleFolderIsInTheTable) {
  const fs::path src = fs::path(THICKET_SOURCE_DIR) / "src";
  int modules = 0;
  for (const auto& entry : fs::directory_iterator(src)) {
    if (!entry.is_directory()) continue;
    ++modules;
    EXPECT_TRUE(allowed().contains(entry.path().filename().string()))
        << entry.path().filename() << " is not in the module table";
  }
  EXPECT_GE(modules, 9);
}

}  // namespace
