#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"

namespace thicket::core {
namespace {
namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("thicket_staged_" + name);
  fs::remove_all(p);
  return p;
}

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

TEST(StagedFolder, AppearsOnlyOnCommit) {
  const fs::path target = fresh("commit");
  {
    StagedFolder f(target, "manifest.json");
    touch(f.path() / "manifest.json");
    EXPECT_FALSE(fs::exists(target));
    f.commit();
  }
  EXPECT_TRUE(fs::exists(target / "manifest.json"));
  fs::remove_all(target);
}

TEST(StagedFolder, UncommittedLeavesNothing) {
  const fs::path target = fresh("abandon");
  fs::path tmp;
  {
    StagedFolder f(target, "manifest.json");
    tmp = f.path();
    touch(tmp / "half.bin");
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(tmp));
}

// The folders made above the target go again with it; one that was there stays.
TEST(StagedFolder, UncommittedRemovesTheFoldersItMadeAboveTheTarget) {
  const fs::path base = fresh("parents");
  fs::create_directories(base);
  { StagedFolder f(base / "a" / "b" / "out", "manifest.json"); }
  EXPECT_FALSE(fs::exists(base / "a"));
  EXPECT_TRUE(fs::exists(base));
  {
    StagedFolder f(base / "a" / "b" / "out", "manifest.json");
    touch(base / "a" / "kept.txt");  // another's file in a folder it made: left alone
  }
  EXPECT_TRUE(fs::exists(base / "a" / "kept.txt"));
  EXPECT_FALSE(fs::exists(base / "a" / "b"));
  fs::remove_all(base);
}

// "." names no folder that could be built beside its place; a link to a folder has the folder
// replaced and stays a link.
TEST(StagedFolder, DotIsRefusedAndALinkKeepsPointingAtTheNewFolder) {
  EXPECT_THROW(StagedFolder(".", "manifest.json"), InputError);
  EXPECT_THROW(StagedFolder("a/..", "manifest.json"), InputError);
  const fs::path base = fresh("link");
  fs::create_directories(base / "real");
  fs::create_directory_symlink(base / "real", base / "link");
  {
    StagedFolder f(base / "link", "manifest.json");
    touch(f.path() / "manifest.json");
    f.commit();
  }
  EXPECT_TRUE(fs::is_symlink(base / "link"));
  EXPECT_TRUE(fs::exists(base / "real" / "manifest.json"));
  fs::remove_all(base);
}

TEST(StagedFolder, ReplacesAnEarlierOutputButNotAStrangeFolder) {
  const fs::path target = fresh("replace");
  fs::create_directories(target);
  touch(target / "manifest.json");
  touch(target / "old.bin");
  {
    StagedFolder f(target, "manifest.json");
    touch(f.path() / "manifest.json");
    f.commit();
  }
  EXPECT_FALSE(fs::exists(target / "old.bin"));
  const fs::path strange = fresh("strange");
  fs::create_directories(strange);
  touch(strange / "thesis.tex");
  EXPECT_THROW(StagedFolder(strange, "manifest.json"), InputError);
  EXPECT_TRUE(fs::exists(strange / "thesis.tex"));
  fs::remove_all(target);
  fs::remove_all(strange);
}

}  // namespace
}  // namespace thicket::core
