// A claim on one run of an experiment folder, so that processes sharing the folder (shards on
// several machines over NFS, a shard resubmitted while the first is still running) never fly
// one run at once: runs/<condition>/.seed-<n>.claim, created exclusively (O_CREAT | O_EXCL,
// atomic on local file systems and NFS v3 and later) and holding its owner's tag, PID@HOST
// (thicket/core/process_tag.h). The claim goes with its owner: released when the object is
// destroyed, removed on SIGINT and SIGTERM (what Slurm sends at a time limit or scancel), and
// taken over from an owner of this host that is gone. A claim left by a machine that crashed
// is not taken over (no process can tell from here that it is gone): delete the file.
#pragma once

#include <filesystem>
#include <string>

namespace thicket::experiment {

class RunClaim {
 public:
  // Tries to claim the run folder `run_dir` (its parent must exist).
  explicit RunClaim(std::filesystem::path run_dir);
  ~RunClaim();
  RunClaim(const RunClaim&) = delete;
  RunClaim& operator=(const RunClaim&) = delete;

  // Whether this process holds the claim.
  bool held() const { return held_; }
  // The tag of the process that holds it (this one's when held()).
  const std::string& holder() const { return holder_; }
  // The claim file: <parent>/.<name>.claim.
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::string holder_;
  bool held_ = false;
};

}  // namespace thicket::experiment
