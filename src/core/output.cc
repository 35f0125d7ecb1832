#include "thicket/core/output.h"

#include <unistd.h>

#include "thicket/core/errors.h"

namespace thicket::core {

StagedOutput::StagedOutput(std::filesystem::path dir) : dir_(std::move(dir)) {
  if (dir_.empty()) dir_ = ".";
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) {
    throw InputError(dir_.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
}

StagedOutput::~StagedOutput() {
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
  }
}

std::filesystem::path StagedOutput::stage(const std::string& name) {
  auto final_path = dir_ / name;
  auto tmp = dir_ / ("." + name + ".tmp-" + std::to_string(::getpid()));
  staged_.emplace_back(tmp, final_path);
  return tmp;
}

void StagedOutput::commit() {
  // Check every target first, so that a bad one leaves all of them untouched.
  for (const auto& [tmp, final_path] : staged_) {
    if (!std::filesystem::exists(tmp)) {
      throw InputError(final_path.string() + ": was staged but never written");
    }
    if (std::filesystem::is_directory(final_path)) {
      throw InputError(final_path.string() + ": is a folder; cannot write a file there");
    }
  }
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    std::filesystem::rename(tmp, final_path, ec);
    if (ec) throw InputError(final_path.string() + ": cannot write (" + ec.message() + ")");
  }
  staged_.clear();
}

namespace {
bool replaceable(const std::filesystem::path& dir, const std::string& marker) {
  if (!std::filesystem::exists(dir)) return true;
  if (!std::filesystem::is_directory(dir)) return false;
  return std::filesystem::is_empty(dir) || std::filesystem::exists(dir / marker);
}
}  // namespace

StagedFolder::StagedFolder(std::filesystem::path target, std::string marker)
    : target_(std::move(target)), marker_(std::move(marker)) {
  if (target_.empty()) throw InputError("output folder: no path given");
  if (!target_.has_filename()) target_ = target_.parent_path();
  if (!replaceable(target_, marker_)) {
    throw InputError(target_.string() + ": exists and is not an earlier output (no " + marker_ +
                     "); choose another --out");
  }
  const std::filesystem::path parent =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::string name = ".";  // built by appending: GCC 12 warns falsely on "." + string
  name += target_.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  tmp_ = parent / name;
  std::error_code ec;
  std::filesystem::remove_all(tmp_, ec);
  std::filesystem::create_directories(tmp_, ec);
  if (ec) throw InputError(tmp_.string() + ": cannot create (" + ec.message() + ")");
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(tmp_, ec);
}

void StagedFolder::commit() {
  if (!replaceable(target_, marker_)) {
    throw InputError(target_.string() + ": appeared meanwhile and is not an earlier output");
  }
  std::error_code ec;
  const auto old = tmp_.string() + ".old";
  if (std::filesystem::exists(target_)) {
    std::filesystem::rename(target_, old, ec);
    if (ec) throw InputError(target_.string() + ": cannot replace (" + ec.message() + ")");
  }
  std::filesystem::rename(tmp_, target_, ec);
  if (ec) throw InputError(target_.string() + ": cannot write (" + ec.message() + ")");
  committed_ = true;
  std::filesystem::remove_all(old, ec);
}

}  // namespace thicket::core
