#include "thicket/core/output.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <thread>

#include "fd_write.h"
#include "thicket/core/errors.h"
#include "thicket/core/process_tag.h"

namespace thicket::core {
namespace {

// Staged paths not yet committed, for the signal thread to remove.
std::mutex staged_mutex;
std::set<std::filesystem::path>& staged_paths() {
  static std::set<std::filesystem::path> paths;
  return paths;
}
void track(const std::filesystem::path& p) {
  const std::lock_guard lock(staged_mutex);
  staged_paths().insert(p);
}
void untrack(const std::filesystem::path& p) {
  const std::lock_guard lock(staged_mutex);
  staged_paths().erase(p);
}

// Folders made above a staged folder, deepest -> outermost, removed again (when empty) if it
// is never committed.
std::map<std::filesystem::path, std::filesystem::path>& made_folders() {
  static std::map<std::filesystem::path, std::filesystem::path> folders;
  return folders;
}
// The outermost missing folder of `deepest` and its parents ("" when it exists), noted for the
// signal thread before they are made.
std::filesystem::path note_folders_to_make(const std::filesystem::path& deepest) {
  std::error_code ec;
  std::filesystem::path outermost;
  for (auto p = deepest; !p.empty() && p != p.root_path() && !std::filesystem::exists(p, ec);
       p = p.parent_path()) {
    outermost = p;
  }
  if (!outermost.empty()) {
    const std::lock_guard lock(staged_mutex);
    made_folders()[deepest] = outermost;
  }
  return outermost;
}

// Forgets the note; removes the folders again (when empty) unless kept.
void forget_made_folders(const std::filesystem::path& deepest,
                         const std::filesystem::path& outermost, bool keep);

void remove_empty_folders(const std::filesystem::path& deepest,
                          const std::filesystem::path& outermost) {
  std::error_code ec;
  for (auto p = deepest; !p.empty(); p = p.parent_path()) {
    if (!std::filesystem::is_empty(p, ec) || ec || !std::filesystem::remove(p, ec)) return;
    if (p == outermost) return;
  }
}

void forget_made_folders(const std::filesystem::path& deepest,
                         const std::filesystem::path& outermost, bool keep) {
  if (outermost.empty()) return;
  if (!keep) remove_empty_folders(deepest, outermost);
  const std::lock_guard lock(staged_mutex);
  made_folders().erase(deepest);
}

// Removes parent/<prefix><TAG> (and its ".old") of every owner (PID@HOST) of this host that is
// no longer running; those of other hosts are left alone (a process on another machine sharing
// the folder may still be writing them).
void remove_stale(const std::filesystem::path& parent, const std::string& prefix) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    std::string tag = name.substr(prefix.size());
    if (tag.size() > 4 && tag.compare(tag.size() - 4, 4, ".old") == 0) tag.resize(tag.size() - 4);
    if (!tag_owner_gone(tag)) continue;
    std::filesystem::remove_all(entry.path(), ec);
  }
}

}  // namespace

void remove_on_signal(const std::filesystem::path& p) { track(p); }
void forget_on_signal(const std::filesystem::path& p) { untrack(p); }

void clean_up_on_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread started later
  std::thread([set] {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    {
      const std::lock_guard lock(staged_mutex);
      for (const auto& p : staged_paths()) {
        std::error_code ec;
        std::filesystem::remove_all(p, ec);
      }
      for (const auto& [deepest, outermost] : made_folders()) {
        remove_empty_folders(deepest, outermost);
      }
    }
    std::signal(sig, SIG_DFL);
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    raise(sig);
  }).detach();
}

std::filesystem::path user_path(const std::filesystem::path& p) {
  static const std::regex staged(R"(\.(.+)\.tmp-[0-9]+(@[A-Za-z0-9._-]*)?)");
  std::filesystem::path out;
  for (const auto& part : p) {
    std::smatch m;
    const std::string s = part.string();
    out /= std::regex_match(s, m, staged) ? m[1].str() : s;
  }
  return out;
}

DurableFile::DurableFile(std::filesystem::path path) : path_(std::move(path)) {
  if (std::filesystem::is_directory(path_)) {
    throw InputError(user_path(path_).string() + ": is a folder; cannot write a file there");
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot create");
}

DurableFile::~DurableFile() {
  if (fd_ >= 0) ::close(fd_);
}

void DurableFile::fail(const char* what) {
  const int err = errno;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  throw InputError(user_path(path_).string() + ": " + what + " (" + std::strerror(err) + ")");
}

void DurableFile::write(std::string_view bytes) {
  constexpr std::size_t kBuffer = 1 << 20;
  if (buffer_.size() + bytes.size() > kBuffer) flush();
  if (bytes.size() > kBuffer) {
    write_all(bytes);  // a large piece goes straight through, not copied
  } else {
    buffer_ += bytes;
  }
}

void DurableFile::write_all(std::string_view bytes) {
  if (!detail::write_fully(fd_, bytes.data(), bytes.size())) fail("write failed");
}

void DurableFile::flush() {
  write_all(buffer_);
  buffer_.clear();
}

void DurableFile::close() {
  flush();
  if (::fsync(fd_) != 0) fail("write failed");
  const int fd = fd_;
  fd_ = -1;  // fail() must not close it again
  if (::close(fd) != 0) fail("write failed");
}

void write_file(const std::filesystem::path& path, std::string_view bytes) {
  DurableFile f(path);
  f.write(bytes);
  f.close();
}

void check_output_file(const std::filesystem::path& final_path) {
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(final_path, ec);
  if (std::filesystem::is_directory(status)) {
    throw InputError(final_path.string() + ": is a folder; cannot write a file there");
  }
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw InputError(final_path.string() +
                     ": is not a regular file (a device, a pipe or a link); outputs are written "
                     "whole under a temporary name and renamed into place, so name a file");
  }
}

StagedOutput::StagedOutput(std::filesystem::path dir) : dir_(std::move(dir)) {
  if (dir_.empty()) dir_ = ".";
  // Removed again, when empty, if nothing is committed (on SIGINT and SIGTERM too).
  created_dir_ = note_folders_to_make(dir_);
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) {
    forget_made_folders(dir_, created_dir_, false);
    throw InputError(dir_.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
}

StagedOutput::~StagedOutput() {
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    untrack(tmp);
  }
  forget_made_folders(dir_, created_dir_, committed_);
}

void StagedOutput::write(const std::string& name, std::string_view bytes) {
  write_file(stage(name), bytes);
}

std::filesystem::path StagedOutput::stage(const std::string& name) {
  auto final_path = dir_ / name;
  check_output_file(final_path);
  // Left by a writer that was killed (kill -9) before it could remove them.
  remove_stale(dir_, "." + name + ".tmp-");
  auto tmp = dir_ / ("." + name + ".tmp-" + process_tag());
  staged_.emplace_back(tmp, final_path);
  track(tmp);
  return tmp;
}

void StagedOutput::commit() {
  // Check every target first, so that a bad one leaves all of them untouched.
  for (const auto& [tmp, final_path] : staged_) {
    if (!std::filesystem::exists(tmp)) {
      throw InputError(final_path.string() + ": was staged but never written");
    }
    check_output_file(final_path);
  }
  for (const auto& [tmp, final_path] : staged_) {
    std::error_code ec;
    std::filesystem::rename(tmp, final_path, ec);
    if (ec) throw InputError(final_path.string() + ": cannot write (" + ec.message() + ")");
    untrack(tmp);
  }
  staged_.clear();
  committed_ = true;
  forget_made_folders(dir_, created_dir_, true);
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
  const std::string given = target_.string();
  target_ = target_.lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();  // "out/"
  // The folder is built beside its target and renamed into place: "." or ".." cannot be.
  if (target_.empty() || target_.filename() == "." || target_.filename() == "..") {
    throw InputError(given +
                     ": name the output folder itself (it is built beside its place and "
                     "renamed into it), e.g. --out out");
  }
  // A link to a folder: the folder it points to is replaced, and the link kept.
  std::error_code link_ec;
  if (std::filesystem::is_symlink(target_, link_ec)) {
    target_ = std::filesystem::canonical(target_, link_ec);
    if (link_ec) throw InputError(given + ": a link to nowhere (" + link_ec.message() + ")");
  }
  if (!replaceable(target_, marker_)) {
    throw InputError(target_.string() + ": exists and is not an earlier output (no " + marker_ +
                     "); choose another --out");
  }
  const std::filesystem::path parent =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  std::string name = ".";  // built by appending: GCC 12 warns falsely on "." + string
  name += target_.filename().string();
  name += ".tmp-";
  const std::string prefix = name;
  name += process_tag();
  tmp_ = parent / name;
  // Removed again, when empty, if nothing is committed.
  created_parent_ = note_folders_to_make(parent);
  std::error_code ec;
  remove_stale(parent, prefix);
  track(tmp_);
  std::filesystem::remove_all(tmp_, ec);
  std::filesystem::create_directories(tmp_, ec);
  if (ec) {
    forget_made_folders(parent, created_parent_, false);
    throw InputError(target_.string() + ": cannot create the output folder (" + ec.message() + ")");
  }
}

StagedFolder::~StagedFolder() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(tmp_, ec);
  untrack(tmp_);
  forget_made_folders(tmp_.parent_path(), created_parent_, false);
}

void StagedFolder::write(const std::string& name, std::string_view bytes) const {
  write_file(stage(name), bytes);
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
  untrack(tmp_);
  forget_made_folders(tmp_.parent_path(), created_parent_, true);
  std::filesystem::remove_all(old, ec);
}

}  // namespace thicket::core
