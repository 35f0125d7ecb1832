#include "thicket/experiment/run_claim.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"
#include "thicket/core/process_tag.h"

namespace thicket::experiment {
namespace fs = std::filesystem;

namespace {

// Creates `path` holding `tag`, only if it does not exist.
bool create_exclusive(const fs::path& path, const std::string& tag) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw core::InputError(path.string() + ": cannot create the claim of this run (" +
                           std::strerror(errno) + ")");
  }
  const std::string line = tag + "\n";
  const bool ok = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!ok) {
    std::error_code ec;
    fs::remove(path, ec);
    throw core::InputError(path.string() + ": cannot write the claim of this run");
  }
  return true;
}

std::string read_tag(const fs::path& path) {
  std::ifstream in(path);
  std::string tag;
  std::getline(in, tag);
  return tag;
}

}  // namespace

RunClaim::RunClaim(fs::path run_dir) {
  std::string name = ".";
  name += run_dir.filename().string();
  name += ".claim";
  path_ = run_dir.parent_path() / name;
  const std::string me = core::process_tag();
  // Twice at most: once more after taking over the claim of a process that is gone.
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (create_exclusive(path_, me)) {
      core::remove_on_signal(path_);
      held_ = true;
      holder_ = me;
      return;
    }
    holder_ = read_tag(path_);
    // Just created and not yet filled by its owner: read as held (an empty tag is never gone).
    if (!core::tag_owner_gone(holder_)) return;
    // Moved aside under a name of this process, then checked: had another process taken the
    // dead claim over meanwhile, its claim is what was moved, and it is put back.
    const fs::path aside = path_.string() + ".stale-" + me;
    std::error_code ec;
    fs::rename(path_, aside, ec);
    if (ec) continue;
    const std::string moved = read_tag(aside);
    if (moved != holder_) {
      if (!fs::exists(path_)) fs::rename(aside, path_, ec);
      holder_ = moved;
      return;
    }
    fs::remove(aside, ec);
  }
}

RunClaim::~RunClaim() {
  if (!held_) return;
  std::error_code ec;
  if (read_tag(path_) == holder_) fs::remove(path_, ec);
  core::forget_on_signal(path_);
}

}  // namespace thicket::experiment
