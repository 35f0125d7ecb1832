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

// A whole output folder built under a temporary name beside it and renamed into place on
// commit(); an uncommitted one is removed. A folder already at the target is replaced only
// if it holds `marker` (e.g. the manifest of an earlier data set); any other non-empty
// folder there is refused at construction, before any work is done.
class StagedFolder {
 public:
  StagedFolder(std::filesystem::path target, std::string marker);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // The temporary folder to write into.
  const std::filesystem::path& path() const { return tmp_; }
  const std::filesystem::path& target() const { return target_; }
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  std::string marker_;
  bool committed_ = false;
};

}  // namespace thicket::core
