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

}  // namespace thicket::core
