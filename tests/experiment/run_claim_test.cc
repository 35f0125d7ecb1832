// Claims on runs: exclusive, released by their owner, taken over from a process of this host
// that is gone, never from one of another host.
#include "thicket/experiment/run_claim.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../support/scratch_dir.h"
#include "thicket/core/process_tag.h"

namespace thicket::experiment {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path p = test::scratch_dir() / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string read_line(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  return s;
}

TEST(RunClaim, ExclusiveAndReleased) {
  const fs::path dir = fresh("exclusive");
  {
    RunClaim first(dir / "seed-1");
    ASSERT_TRUE(first.held());
    EXPECT_EQ(first.holder(), core::process_tag());
    EXPECT_EQ(first.path(), dir / ".seed-1.claim");
    EXPECT_EQ(read_line(first.path()), core::process_tag());
    const RunClaim second(dir / "seed-1");  // the owner is alive (this very process)
    EXPECT_FALSE(second.held());
    EXPECT_EQ(second.holder(), core::process_tag());
    const RunClaim other(dir / "seed-2");
    EXPECT_TRUE(other.held());
  }
  EXPECT_FALSE(fs::exists(dir / ".seed-1.claim"));
  EXPECT_FALSE(fs::exists(dir / ".seed-2.claim"));
  EXPECT_TRUE(RunClaim(dir / "seed-1").held());
}

TEST(RunClaim, TakenOverOnlyFromAGoneProcessOfThisHost) {
  const fs::path dir = fresh("stale");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  ASSERT_EQ(waitpid(child, nullptr, 0), child);  // now a PID of no process
  std::ofstream(dir / ".seed-1.claim") << child << "@" << core::host_name() << "\n";
  std::ofstream(dir / ".seed-2.claim") << child << "@another-host\n";
  std::ofstream(dir / ".seed-3.claim") << "";  // being written by its owner
  {
    const RunClaim gone(dir / "seed-1");
    EXPECT_TRUE(gone.held());
    EXPECT_EQ(read_line(dir / ".seed-1.claim"), core::process_tag());
    const RunClaim elsewhere(dir / "seed-2");
    EXPECT_FALSE(elsewhere.held());
    EXPECT_EQ(elsewhere.holder(), std::to_string(child) + "@another-host");
    EXPECT_FALSE(RunClaim(dir / "seed-3").held());
  }
  EXPECT_FALSE(fs::exists(dir / ".seed-1.claim"));
  EXPECT_TRUE(fs::exists(dir / ".seed-2.claim"));  // not ours to remove
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".stale-"), std::string::npos) << e.path();
  }
}

TEST(ProcessTag, NamesThisProcessAndHost) {
  EXPECT_EQ(core::process_tag(), std::to_string(getpid()) + "@" + core::host_name());
  EXPECT_EQ(core::host_name().find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-"),
            std::string::npos);
  EXPECT_FALSE(core::tag_owner_gone(core::process_tag()));
  EXPECT_FALSE(core::tag_owner_gone(std::to_string(getppid()) + "@" + core::host_name()));
  EXPECT_FALSE(core::tag_owner_gone(""));
  EXPECT_FALSE(core::tag_owner_gone("abc@" + core::host_name()));
  // A child that has ended but is not reaped yet (a zombie, as under a container's first
  // process that never reaps) is gone; reaped, it is gone too.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  const std::string tag = std::to_string(child) + "@" + core::host_name();
  siginfo_t info{};
  ASSERT_EQ(waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOWAIT), 0);  // not reaped
  EXPECT_TRUE(core::tag_owner_gone(tag));
  ASSERT_EQ(waitpid(child, nullptr, 0), child);
  EXPECT_TRUE(core::tag_owner_gone(tag));
}

}  // namespace
}  // namespace thicket::experiment
