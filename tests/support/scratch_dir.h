// A scratch folder of the running test alone (its suite, name and process), so that tests
// which ctest runs side by side never write the same file.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace thicket::test {

// <tmp>/thicket_tests/<Suite>.<Test>.<pid>, created (emptied first) on the test's first call
// and removed when the test program ends.
inline std::filesystem::path scratch_dir() {
  struct Made {
    std::vector<std::filesystem::path> dirs;
    ~Made() {
      std::error_code ec;
      for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
  };
  static Made all;
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name =
      info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("no_test");
  std::string safe;
  for (const char c : name) safe += (c == '/' ? '_' : c);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "thicket_tests" /
                                    (safe + "." + std::to_string(::getpid()));
  static thread_local std::filesystem::path made;
  if (made != dir) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    made = dir;
    all.dirs.push_back(dir);
  }
  return dir;
}

}  // namespace thicket::test
