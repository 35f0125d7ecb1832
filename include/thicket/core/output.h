// Outputs that are never half-written: files are written under temporary names and renamed
// into place only when the whole job has succeeded.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace thicket::core {

// Staged files and folders are named ".NAME.tmp-PID@HOST" beside their target (process_tag.h):
// unique across the machines that share a folder.

// `p` as the user named it: staging names ".NAME.tmp-PID@HOST" in it read as NAME again.
std::filesystem::path user_path(const std::filesystem::path& p);

// From now on SIGINT and SIGTERM remove every uncommitted staged file and folder, then end
// the process with that signal. Call once at the start of main, before any thread starts.
void clean_up_on_signals();

// `p` is removed as an uncommitted staged file is when SIGINT or SIGTERM ends the process (a
// claim file, say); forget_on_signal(p) once it has been released.
void remove_on_signal(const std::filesystem::path& p);
void forget_on_signal(const std::filesystem::path& p);

// A file written durably as a stream, for outputs too large to hold in memory: every write
// checked, then fsync and close in close(). Failures throw InputError naming user_path(path)
// and the system's reason (e.g. no space left on device). Not closed: the file is left as
// it is, for the staging around it to remove.
class DurableFile {
 public:
  explicit DurableFile(std::filesystem::path path);  // created, or truncated
  ~DurableFile();
  DurableFile(const DurableFile&) = delete;
  DurableFile& operator=(const DurableFile&) = delete;

  void write(std::string_view bytes);
  void close();

 private:
  void write_all(std::string_view bytes);
  void flush();
  [[noreturn]] void fail(const char* what);

  std::filesystem::path path_;
  int fd_ = -1;
  std::string buffer_;
};

// What an output file staged and renamed into place may replace: nothing, or a regular file.
// InputError when `path` is a folder, a device (/dev/null), a pipe or a link: the rename would
// replace it with a regular file.
void check_output_file(const std::filesystem::path& path);

// Whether `inner` is `outer` or lies inside it (absolute, lexically: links not followed).
bool path_within(const std::filesystem::path& inner, const std::filesystem::path& outer);

// An input by the flag that names it: {"--gt", "gt.pfm"}.
using NamedInput = std::pair<std::string, std::string>;
// InputError when the output `out` is one of the inputs, lies inside an input folder (a data
// set), or, as a folder replaced whole, holds one of them. `out_flag` names it in the message.
void refuse_output_over_inputs(const std::string& out, const std::vector<NamedInput>& inputs,
                               const std::string& out_flag = "--out");

// `bytes` written to `path` by a DurableFile.
void write_file(const std::filesystem::path& path, std::string_view bytes);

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
  // stage(name) and write_file() in one.
  void write(const std::string& name, std::string_view bytes);
  // Renames every staged file into place.
  void commit();

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path created_dir_;  // the outermost folder made for dir_, if any
  bool committed_ = false;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;
};

// A whole output folder built under a temporary name beside it and renamed into place on
// commit(); an uncommitted one is removed. A folder already at the target is replaced only
// if it holds `marker` (e.g. the manifest of an earlier data set); any other non-empty
// folder there is refused at construction, before any work is done. Temporary folders of
// the same target left by processes that are gone (kill -9) are removed then too.
class StagedFolder {
 public:
  StagedFolder(std::filesystem::path target, std::string marker);
  ~StagedFolder();
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;

  // The temporary folder to write into.
  const std::filesystem::path& path() const { return tmp_; }
  const std::filesystem::path& target() const { return target_; }
  // Where to write `name` (inside path()), and write_file() there: the files of a folder
  // output, which lands whole on commit().
  std::filesystem::path stage(const std::string& name) const { return tmp_ / name; }
  void write(const std::string& name, std::string_view bytes) const;
  void commit();

 private:
  std::filesystem::path target_, tmp_;
  std::filesystem::path created_parent_;  // the outermost folder above target_ made for it
  std::string marker_;
  bool committed_ = false;
};

}  // namespace thicket::core
