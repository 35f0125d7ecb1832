// thicket experiment in shards: --shard K/N shares of the smoke plan flown into one folder or
// into several, merged (--merge, --merge --from), give the tables of one run on one machine
// (wall-time measures aside); missing runs are named; --list; claims of runs held by other
// processes are respected, those of processes that are gone taken over, and those of a shard
// ended by SIGTERM released.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "cli_run.h"
#include "experiment_compare.h"
#include "thicket/core/process_tag.h"

namespace thicket::app {
namespace {
namespace THICKET_UNITY_ID {  // this file's own helpers, in a unity build too

namespace fs = std::filesystem;
using cli::csv_without_timing;
using cli::table_without_timing;
using cli::without_timing;
using nlohmann::json;

const std::string kSmoke = std::string(THICKET_SOURCE_DIR) + "/config/experiments/smoke.yml";
const std::string kExperiment = "--quiet experiment --no-plots --plan " + kSmoke;

fs::path scratch(const std::string& name) {
  return cli::scratch_in("thicket_experiment_shards_test", name);
}

json results(const fs::path& dir) { return json::parse(cli::read_text(dir / "results.json")); }

// The tables of `dir` equal those of `reference`, wall-time measures aside.
void expect_same_tables(const fs::path& reference, const fs::path& dir) {
  EXPECT_EQ(without_timing(results(reference)), without_timing(results(dir)));
  EXPECT_EQ(csv_without_timing(reference / "results.csv"), csv_without_timing(dir / "results.csv"));
  EXPECT_EQ(table_without_timing(reference / "table.md"), table_without_timing(dir / "table.md"));
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The one-machine experiment of the smoke plan, flown once per test (a folder of each test's
// own: ctest runs them at once).
const fs::path& reference() {
  static const fs::path dir = [] {
    const fs::path d = scratch(std::string("reference-") +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    const cli::Outcome r = cli::run(kExperiment + " --out " + d.string());
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

TEST(ExperimentShards, ListGivesEveryRunToExactlyOneShard) {
  const cli::Outcome all = cli::run("experiment --plan " + kSmoke + " --list");
  ASSERT_EQ(all.code, 0) << all.output;
  const auto runs = lines(all.output);
  ASSERT_EQ(runs.size(), 4u) << all.output;
  EXPECT_EQ(runs[0].rfind("high\t1\t", 0), 0u) << runs[0];  // plan order: condition, seed, cost
  EXPECT_GT(std::stod(runs[0].substr(runs[0].rfind('\t') + 1)), 0.0) << runs[0];
  std::multiset<std::string> shared;
  for (const std::string k : {"0", "1"}) {
    const cli::Outcome r = cli::run("experiment --plan " + kSmoke + " --list --shard " + k + "/2");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(lines(r.output).size(), 2u) << r.output;  // equal costs: two runs each
    for (const auto& l : lines(r.output)) shared.insert(l);
  }
  EXPECT_EQ(shared, std::multiset<std::string>(runs.begin(), runs.end()));
}

TEST(ExperimentShards, ShardsInOneFolderMergeIntoTheTablesOfOneMachine) {
  const fs::path out = scratch("one-folder");
  const std::string into = kExperiment + " --out " + out.string();
  ASSERT_EQ(cli::run(into + " --shard 1/2").code, 0);
  // Shard 1 alone: no tables; the merge names the two runs of shard 0 and writes nothing.
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  const cli::Outcome early = cli::run(into + " --merge");
  EXPECT_EQ(early.code, 2) << early.output;
  const cli::Outcome left =
      cli::run("experiment --plan " + kSmoke + " --list --out " + out.string());
  for (const auto& l : lines(left.output)) {
    const std::string name = "runs/" + l.substr(0, l.find('\t')) + "/seed-" +
                             l.substr(l.find('\t') + 1, l.rfind('\t') - l.find('\t') - 1);
    EXPECT_NE(early.output.find(name), std::string::npos) << name << "\n" << early.output;
  }
  EXPECT_EQ(lines(left.output).size(), 2u) << left.output;
  // Listed against the folder with another configuration: refused, as flying into it is.
  const cli::Outcome other = cli::run(
      "--set sim.encounters.encounter_distance_m=1.5 experiment "
      "--plan " +
      kSmoke + " --list --out " + out.string());
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(other.output.find("flown with another configuration"), std::string::npos)
      << other.output;
  EXPECT_NE(early.output.find("2 of 4 runs missing"), std::string::npos) << early.output;
  EXPECT_FALSE(fs::exists(out / "results.csv"));

  const cli::Outcome zero = cli::run(kExperiment + " --out " + out.string() + " --shard 0/2");
  ASSERT_EQ(zero.code, 0) << zero.output;
  const cli::Outcome merged = cli::run(into + " --merge");
  ASSERT_EQ(merged.code, 0) << merged.output;
  expect_same_tables(reference(), out);
  // A shard run again flies nothing.
  const cli::Outcome again = cli::run("experiment --no-plots --plan " + kSmoke + " --out " +
                                      out.string() + " --shard 0/2");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("0 runs to fly"), std::string::npos) << again.output;
}

TEST(ExperimentShards, MoreSeedsAreFlownAndMergedOnlyWithTheSameSeeds) {
  const cli::Outcome listed = cli::run("experiment --plan " + kSmoke + " --seeds 3 --list");
  ASSERT_EQ(listed.code, 0) << listed.output;
  EXPECT_EQ(lines(listed.output).size(), 6u) << listed.output;  // 2 conditions x seeds 1..3
  const fs::path out = scratch("three-seeds");
  const std::string into = kExperiment + " --out " + out.string();
  for (const std::string k : {"0", "1"}) {
    const cli::Outcome r = cli::run(into + " --seeds 3 --shard " + k + "/2");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  EXPECT_TRUE(fs::exists(out / "runs/low/seed-3/summary.json"));
  // Without --seeds the merge would read seeds 1 and 2 only: refused, naming a run of seed 3.
  const cli::Outcome partial = cli::run(into + " --merge");
  EXPECT_EQ(partial.code, 2) << partial.output;
  EXPECT_NE(partial.output.find("runs/high/seed-3"), std::string::npos) << partial.output;
  EXPECT_NE(partial.output.find("--seeds"), std::string::npos) << partial.output;
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  const cli::Outcome merged = cli::run(into + " --seeds 3 --merge");
  ASSERT_EQ(merged.code, 0) << merged.output;
  EXPECT_EQ(results(out)["runs"].size(), 6u);
  EXPECT_EQ(cli::run("experiment --plan " + kSmoke + " --seeds 0 --list").code, 2);
}

TEST(ExperimentShards, SeparateFoldersMergeFromThem) {
  const fs::path a = scratch("shard-a"), b = scratch("shard-b"), out = scratch("merged");
  ASSERT_EQ(cli::run(kExperiment + " --out " + a.string() + " --shard 0/2").code, 0);
  ASSERT_EQ(cli::run(kExperiment + " --out " + b.string() + " --shard 1/2").code, 0);
  const cli::Outcome r =
      cli::run("experiment --no-plots --plan " + kSmoke + " --out " + out.string() +
               " --merge --from " + a.string() + " " + b.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 copied in from 2 folders"), std::string::npos) << r.output;
  expect_same_tables(reference(), out);
  EXPECT_TRUE(fs::exists(out / "runs" / "low" / "seed-2" / "overhead.png"));

  // Merged with fewer --seeds than the shards flew: refused, naming a run left out.
  const fs::path fewer = scratch("fewer");
  const cli::Outcome dropped =
      cli::run("experiment --no-plots --plan " + kSmoke + " --seeds 1 --out " + fewer.string() +
               " --merge --from " + a.string() + " " + b.string());
  EXPECT_EQ(dropped.code, 2) << dropped.output;
  EXPECT_NE(dropped.output.find("seed-2"), std::string::npos) << dropped.output;
  EXPECT_NE(dropped.output.find("--seeds"), std::string::npos) << dropped.output;
  EXPECT_FALSE(fs::exists(fewer / "results.csv"));

  // A damaged summary in a shard: refused, naming it where it is; nothing is copied.
  const fs::path damaged = scratch("damaged"), into = scratch("into");
  fs::copy(b, damaged, fs::copy_options::recursive);
  for (const auto& e : fs::recursive_directory_iterator(damaged)) {
    if (e.path().filename() == "summary.json") std::ofstream(e.path()) << "{";
  }
  const cli::Outcome bad_summary =
      cli::run("experiment --no-plots --plan " + kSmoke + " --out " + into.string() +
               " --merge --from " + a.string() + " " + damaged.string());
  EXPECT_EQ(bad_summary.code, 2) << bad_summary.output;
  EXPECT_NE(bad_summary.output.find(damaged.string()), std::string::npos) << bad_summary.output;
  for (const std::string cond : {"high", "low"}) {
    for (const std::string seed : {"seed-1", "seed-2"}) {
      EXPECT_FALSE(fs::exists(into / "runs" / cond / seed)) << cond << " " << seed;
    }
  }

  // A shard flown with another configuration is refused, naming the key; nothing is copied.
  const fs::path c = scratch("shard-c"), refused = scratch("refused");
  ASSERT_EQ(cli::run("--quiet --set sim.encounters.encounter_distance_m=1.5 experiment "
                     "--no-plots --plan " +
                     kSmoke + " --out " + c.string() + " --shard 1/2")
                .code,
            0);
  const cli::Outcome bad =
      cli::run("experiment --no-plots --plan " + kSmoke + " --out " + refused.string() +
               " --merge --from " + a.string() + " " + c.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("encounter_distance_m"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(refused / "runs" / "high" / "seed-1"));
}

TEST(ExperimentShards, ClaimsOfLiveProcessesAreRespectedAndThoseOfGoneOnesTakenOver) {
  const fs::path out = scratch("claims");
  fs::create_directories(out / "runs" / "high");
  fs::create_directories(out / "runs" / "low");
  // high seed-1: held by this test process (alive); low seed-1: by a process that is gone.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(waitpid(child, nullptr, 0), child);
  const std::string live = std::to_string(getpid()) + "@" + core::host_name();
  const std::string gone = std::to_string(child) + "@" + core::host_name();
  std::ofstream(out / "runs" / "high" / ".seed-1.claim") << live << "\n";
  std::ofstream(out / "runs" / "low" / ".seed-1.claim") << gone << "\n";
  const cli::Outcome r = cli::run("experiment --no-plots --plan " + kSmoke + " --out " +
                                  out.string() + " --shard 0/1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("runs/high/seed-1 (" + live + ")"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "runs" / "high" / "seed-1"));
  EXPECT_TRUE(fs::exists(out / "runs" / "low" / "seed-1" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "runs" / "low" / ".seed-1.claim"));  // taken over, released
  EXPECT_TRUE(fs::exists(out / "runs" / "high" / ".seed-1.claim"));  // not this process's

  // Without --shard a run held elsewhere leaves no tables: exit 2, naming it.
  const cli::Outcome whole =
      cli::run("experiment --no-plots --plan " + kSmoke + " --out " + out.string());
  EXPECT_EQ(whole.code, 2) << whole.output;
  EXPECT_NE(whole.output.find("runs/high/seed-1 (" + live + ")"), std::string::npos)
      << whole.output;
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  fs::remove(out / "runs" / "high" / ".seed-1.claim");  // the holder is done
  ASSERT_EQ(cli::run(kExperiment + " --out " + out.string()).code, 0);
  expect_same_tables(reference(), out);
}

TEST(ExperimentShards, MergedPlotsAreThoseOfOneMachine) {
  const fs::path one = scratch("plots-one"), shards = scratch("plots-shards");
  const std::string plan = "--quiet experiment --plan " + kSmoke;
  const cli::Outcome r = cli::run(plan + " --out " + one.string());
  ASSERT_EQ(r.code, 0) << r.output;
  if (cli::plots_unavailable_here(r.output)) GTEST_SKIP() << "no matplotlib here: " << r.output;
  ASSERT_TRUE(fs::exists(one / "plot_failures.png")) << r.output;
  ASSERT_EQ(cli::run(plan + " --no-plots --out " + shards.string() + " --shard 0/2").code, 0);
  ASSERT_EQ(cli::run(plan + " --no-plots --out " + shards.string() + " --shard 1/2").code, 0);
  ASSERT_EQ(cli::run(plan + " --out " + shards.string() + " --merge").code, 0);
  for (const std::string p : {"plot_distance_between_interventions.png", "plot_failures.png",
                              "plot_trees_avoided.png", "sheet_overheads.png"}) {
    ASSERT_TRUE(fs::exists(shards / p)) << p;
    EXPECT_TRUE(cli::read_text(one / p) == cli::read_text(shards / p)) << p << " differs";
  }
}

// A shard ended by SIGTERM (Slurm's time limit, scancel) leaves no claim and no temporary
// folder: the runs it was flying are free for the next shard that comes.
TEST(ExperimentShards, ATerminatedShardReleasesItsClaims) {
  const fs::path out = scratch("terminated");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(THICKET_BIN, THICKET_BIN, "--quiet", "--set", "sim.flight.distance_m=100000",
          "experiment", "--no-plots", "--jobs", "2", "--shard", "0/1", "--plan", kSmoke.c_str(),
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  const fs::path claim = out / "runs" / "high" / ".seed-1.claim";
  for (int i = 0; i < 600 && !fs::exists(claim); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(fs::exists(claim)) << "the shard never claimed its first run";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // flying by now
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".claim"), std::string::npos) << e.path();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << e.path();
  }
}

TEST(ExperimentShards, BadShardFlagsExitTwo) {
  for (const std::string flags :
       {"--shard 2/2", "--shard 1", "--shard -1/2", "--shard 0/0", "--shard a/b", "--from x",
        "--merge --shard 0/2", "--merge --list"}) {
    const cli::Outcome r = cli::run("experiment --plan " + kSmoke + " " + flags + " --out " +
                                    scratch("bad-flags").string());
    EXPECT_EQ(r.code, 2) << flags << "\n" << r.output;
    EXPECT_NE(r.output.find(flags.substr(0, flags.find(' '))), std::string::npos) << flags << "\n"
                                                                                  << r.output;
  }
}

}  // namespace THICKET_UNITY_ID
}  // namespace
}  // namespace thicket::app
