// Outputs that are never half-written: files are written under temporary names and renamed
// into place only when the whole job has succeeded.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace thicket::core {

class StagedOutput {
 public:
  // Files will land in `dir` (created when needed).
  explicit StagedOutput(std::filesystem::path dir);
  // Removes staged files that were never committed.
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  // A temporary path to write `name` to; it becomes dir/name on commit().
  std::filesystem::path stage(const std::string& name);
  // Renames every staged file into place.
  void commit();

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;
};

}  // namespace thicket::core
