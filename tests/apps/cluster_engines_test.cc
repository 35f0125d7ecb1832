// The experiment on the engines people run it on (docs/cli.md, "Experiments on many
// machines"): a single-node Slurm cluster on 127.0.0.1 started for the test (slurmctld and
// slurmd in the foreground, a generated slurm.conf, no authentication: a test only) runs the
// smoke plan as a job array of 2 shards and a merge job (scripts/slurm/submit.sh); GNU
// parallel runs it in 2 shards (scripts/parallel/experiment.sh). A lost run is flown again by
// `submit.sh --resubmit`, which submits only its shard. Every merged result equals
// those of one `thicket experiment` on this machine, wall-time measures aside. Skipped where
// Slurm or GNU parallel are not installed (scripts/install-deps.sh installs them).
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/local_port.h"
#include "cli_run.h"
#include "experiment_compare.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSmoke = std::string(THICKET_SOURCE_DIR) + "/config/experiments/smoke.yml";
const std::string kScripts = std::string(THICKET_SOURCE_DIR) + "/scripts";

// A program on PATH (or in the sbin folders, where Debian puts the daemons); "" if none.
std::string find_program(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/usr/local/sbin:/sbin";
  std::istringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path p = fs::path(dir) / name;
    if (!dir.empty() && ::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// A shell command's exit status and output (stdout and stderr).
cli::Outcome shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

using test::free_local_port;

// Starts `argv` with stdout and stderr into `log`; its process id.
pid_t start(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

// Ends `pid` (SIGTERM, then SIGKILL after 10 s) and reaps it.
void stop(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

// Polls `done` every 200 ms for at most `seconds`.
template <typename F>
bool wait_for(F done, int seconds) {
  for (int i = 0; i < seconds * 5; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return done();
}

std::string tail(const fs::path& p, std::size_t chars = 3000) {
  const std::string text = cli::read_text(p);
  return text.size() > chars ? text.substr(text.size() - chars) : text;
}

// One Slurm node on 127.0.0.1 with two CPUs: everything (configuration, state, spool, logs,
// pid files) under `dir`; both daemons stopped by their process ids when it goes.
class SlurmCluster {
 public:
  explicit SlurmCluster(const fs::path& dir) : dir_(dir) {
    for (const char* sub : {"state", "spool", "log"}) fs::create_directories(dir / sub);
    conf_ = dir / "slurm.conf";
    const std::string d = dir.string();
    std::ofstream(conf_) << "# A single-node test cluster (thicket's cluster_engines_test).\n"
                         << "ClusterName=thicket-test\n"
                         << "SlurmctldHost=localhost(127.0.0.1)\n"
                         << "SlurmctldPort=" << free_local_port() << "\n"
                         << "SlurmdPort=" << free_local_port() << "\n"
                         << "AuthType=auth/none\n"  // for this test only: no munge
                         << "CredType=cred/none\n"
                         << "ProctrackType=proctrack/pgid\n"
                         << "TaskPlugin=task/none\n"
                         << "SchedulerType=sched/builtin\n"
                         << "SelectType=select/cons_tres\n"
                         << "SelectTypeParameters=CR_CPU\n"
                         << "SlurmUser=root\nSlurmdUser=root\n"
                         << "StateSaveLocation=" << d << "/state\n"
                         << "SlurmdSpoolDir=" << d << "/spool\n"
                         << "SlurmctldPidFile=" << d << "/slurmctld.pid\n"
                         << "SlurmdPidFile=" << d << "/slurmd.pid\n"
                         << "SlurmctldLogFile=" << d << "/log/slurmctld.log\n"
                         << "SlurmdLogFile=" << d << "/log/slurmd.log\n"
                         << "ReturnToService=2\nMinJobAge=600\nMpiDefault=none\n"
                         << "JobCompType=jobcomp/none\n"
                         << "AccountingStorageType=accounting_storage/none\n"
                         << "JobAcctGatherType=jobacct_gather/none\n"
                         << "SlurmdParameters=config_overrides\n"  // two CPUs on any machine
                         << "NodeName=node0 NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=2 "
                            "State=UNKNOWN\n"
                         << "PartitionName=test Nodes=node0 Default=YES MaxTime=INFINITE "
                            "State=UP\n";
    ::setenv("SLURM_CONF", conf_.c_str(), 1);
    ctld_ = start({find_program("slurmctld"), "-D", "-f", conf_.string()}, dir / "log/ctld.out");
    slurmd_ = start({find_program("slurmd"), "-D", "-N", "node0", "-f", conf_.string()},
                    dir / "log/slurmd.out");
  }
  ~SlurmCluster() {
    stop(slurmd_);
    stop(ctld_);
    ::unsetenv("SLURM_CONF");
  }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // Whether the node is up and idle within `seconds`.
  bool ready(int seconds) const {
    return wait_for([] { return shell("sinfo -h -N -o %t").output.rfind("idle", 0) == 0; },
                    seconds);
  }
  // The daemons' logs, for a failure's message.
  std::string logs() const {
    return "slurmctld:\n" + tail(dir_ / "log/ctld.out") + tail(dir_ / "log/slurmctld.log") +
           "\nslurmd:\n" + tail(dir_ / "log/slurmd.out") + tail(dir_ / "log/slurmd.log");
  }

 private:
  fs::path dir_, conf_;
  pid_t ctld_ = -1, slurmd_ = -1;
};

// The smoke plan on this machine, in one process (a folder per test: ctest runs them at once).
fs::path local_reference(const std::string& suite) {
  const fs::path dir =
      cli::scratch_in(suite, std::string("local-") +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
  const cli::Outcome r =
      cli::run("--quiet experiment --no-plots --plan " + kSmoke + " --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  return dir;
}

void expect_same_results(const fs::path& reference, const fs::path& dir) {
  ASSERT_TRUE(fs::exists(dir / "results.csv")) << dir;
  EXPECT_EQ(cli::csv_without_timing(reference / "results.csv"),
            cli::csv_without_timing(dir / "results.csv"));
  EXPECT_EQ(cli::without_timing(json::parse(cli::read_text(reference / "results.json"))),
            cli::without_timing(json::parse(cli::read_text(dir / "results.json"))));
  EXPECT_EQ(cli::table_without_timing(reference / "table.md"),
            cli::table_without_timing(dir / "table.md"));
}

// "shards 12 (array 0-1)" and "merge 13": the job ids submit.sh prints.
std::optional<std::string> job_id(const std::string& output, const std::string& what) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(what + " ", 0) == 0) {
      const std::string rest = line.substr(what.size() + 1);
      return rest.substr(0, rest.find(' '));
    }
  }
  return std::nullopt;
}

TEST(SlurmCluster, ArrayOfTwoShardsAndTheMergeJobGiveTheLocalResults) {
  for (const char* p : {"slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scontrol"}) {
    if (find_program(p).empty()) {
      GTEST_SKIP() << p << " not found: Slurm is not installed (Debian's slurm-wlm; "
                   << "scripts/install-deps.sh installs it)";
    }
  }
  if (::geteuid() != 0) GTEST_SKIP() << "slurmd runs as root in this test, and this is not root";
  const fs::path dir = cli::scratch_dir_in("thicket_cluster_engines_test", "slurm");
  const fs::path out = dir / "experiment";
  const SlurmCluster cluster(dir / "cluster");
  ASSERT_TRUE(cluster.ready(30)) << "the node never became idle\n" << cluster.logs();

  const cli::Outcome submitted =
      shell(kScripts + "/slurm/submit.sh --plan " + kSmoke + " --out " + out.string() +
            " --shards 2 --no-plots --thicket " + THICKET_BIN);
  ASSERT_EQ(submitted.code, 0) << submitted.output;
  const auto shards = job_id(submitted.output, "shards"), merge = job_id(submitted.output, "merge");
  ASSERT_TRUE(shards && merge) << submitted.output;
  EXPECT_NE(submitted.output.find("(array 0-1)"), std::string::npos) << submitted.output;
  const bool finished = wait_for([] { return shell("squeue -h -o %i").output.empty(); }, 180);
  const std::string jobs = shell("scontrol show job").output;
  ASSERT_TRUE(finished) << "jobs still queued after 180 s\n" << jobs << cluster.logs();
  const std::string merge_job = shell("scontrol show job " + *merge).output;
  EXPECT_NE(merge_job.find("JobState=COMPLETED"), std::string::npos)
      << merge_job << tail(out / "logs/merge.out") << tail(out / "logs/shard-0.out");
  // Two array tasks, each of one CPU, both completed.
  EXPECT_EQ(shell("scontrol show job " + *shards + " | grep -c 'JobState=COMPLETED'").output, "2\n")
      << jobs;
  for (const char* task : {"shard-0.out", "shard-1.out"}) {
    EXPECT_TRUE(fs::exists(out / "logs" / task)) << task;
  }
  const fs::path reference = local_reference("thicket_cluster_engines_test");
  expect_same_results(reference, out);

  // A lost run (its shard failed, say): --resubmit submits only the shard that holds it
  // (low seed 2: the shard that lists it), then the merge, and the tables come out the same.
  int holder = -1;
  for (int k = 0; k < 2; ++k) {
    const cli::Outcome listed = shell(std::string(THICKET_BIN) + " experiment --plan " + kSmoke +
                                      " --shard " + std::to_string(k) + "/2 --list");
    if (listed.output.find("low\t2\t") != std::string::npos) holder = k;
  }
  ASSERT_GE(holder, 0) << "no shard lists low seed 2";
  fs::remove_all(out / "runs" / "low" / "seed-2");
  fs::remove(out / "results.csv");
  const cli::Outcome again =
      shell(kScripts + "/slurm/submit.sh --plan " + kSmoke + " --out " + out.string() +
            " --shards 2 --no-plots --resubmit --thicket " + THICKET_BIN);
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("(array " + std::to_string(holder) + ")"), std::string::npos)
      << again.output;
  const auto merge_again = job_id(again.output, "merge");
  ASSERT_TRUE(merge_again) << again.output;
  ASSERT_TRUE(wait_for([] { return shell("squeue -h -o %i").output.empty(); }, 180))
      << shell("scontrol show job").output << cluster.logs();
  EXPECT_NE(shell("scontrol show job " + *merge_again).output.find("JobState=COMPLETED"),
            std::string::npos)
      << tail(out / "logs/merge.out");
  expect_same_results(reference, out);
}

TEST(GnuParallel, TwoShardsMergedGiveTheLocalResults) {
  if (find_program("parallel").empty()) {
    GTEST_SKIP() << "GNU parallel is not installed (Debian's parallel; scripts/install-deps.sh "
                    "installs it)";
  }
  // A folder name with a space and a dollar sign reaches thicket as it is.
  const fs::path out = cli::scratch_in("thicket_cluster_engines_test", "parallel $HOME x");
  const std::string script = kScripts + "/parallel/experiment.sh --plan " + kSmoke +
                             " --shards 2 --jobs 2 --no-plots --thicket " + THICKET_BIN;
  const cli::Outcome r = shell(script + " --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_results(local_reference("thicket_cluster_engines_test"), out);
  // As thicket experiment does, a folder that holds something else is refused, left as it was.
  const fs::path other = cli::scratch_dir_in("thicket_cluster_engines_test", "other");
  std::ofstream(other / "notes.txt") << "mine";
  const cli::Outcome refused = shell(script + " --out " + other.string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("is not an earlier experiment"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(other / "runs"));
  EXPECT_EQ(shell(script + " --out " + other.string() + "/x --shards 1000000").code, 2);
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
