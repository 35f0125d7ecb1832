// Readers and writers at the edge (issue 19): PFM headers read exactly or refused with a
// reason, writes checked to the end (a full device), messages naming the user's path.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "../support/scratch_dir.h"
#include "thicket/core/errors.h"
#include "thicket/core/image_io.h"
#include "thicket/core/input_file.h"
#include "thicket/core/matrix_io.h"
#include "thicket/core/output.h"
#include "thicket/core/process_tag.h"
#include "thicket/core/yaml_file.h"

namespace thicket::core {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::scratch_dir() / name; }

// The PID of a child that has ended and been reaped: a PID of no process (-1 on failure).
pid_t pid_of_no_process() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  if (child < 0 || waitpid(child, nullptr, 0) != child) return -1;
  return child;
}

// A 2x1 little-endian PFM with the given header and the floats 1.5, -2.
std::string pfm(const std::string& header, const std::string& tail = "") {
  const float v[2] = {1.5f, -2.0f};
  const fs::path p = scratch("t.pfm");
  std::ofstream out(p, std::ios::binary);
  out << header;
  out.write(reinterpret_cast<const char*>(v), sizeof v);
  out << tail;
  return p.string();
}

std::string pfm_error(const std::string& path) {
  try {
    read_pfm(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobustIo, PfmWithCrlfHeaderReadsTheSameValues) {
  for (const std::string header : {"Pf\n2 1\n-1\n", "Pf\r\n2 1\r\n-1\r\n"}) {
    const cv::Mat m = read_pfm(pfm(header));
    ASSERT_EQ(m.cols, 2);
    EXPECT_FLOAT_EQ(m.at<float>(0, 0), 1.5f) << header.size();
    EXPECT_FLOAT_EQ(m.at<float>(0, 1), -2.0f) << header.size();
  }
}

TEST(RobustIo, PfmHeaderErrorsSayWhatIsWrong) {
  EXPECT_NE(pfm_error(pfm("Pf\n2 1\n0\n")).find("scale line"), std::string::npos);
  EXPECT_NE(pfm_error(pfm("Pf\n0 1\n-1\n")).find("size line"), std::string::npos);
  EXPECT_NE(pfm_error(pfm("P6\n2 1\n-1\n")).find("first line is not 'Pf'"), std::string::npos);
  EXPECT_NE(pfm_error(pfm("PF\n2 1\n-1\n")).find("colour PFM"), std::string::npos);
  const std::string binary = pfm_error(pfm("\x89PNG\x01\x02\n2 1\n-1\n"));
  EXPECT_NE(binary, "");
  EXPECT_EQ(binary.find('\x89'), std::string::npos) << "echoes binary bytes";
  EXPECT_NE(pfm_error(pfm("Pf\n2 1\n-1\n", "xx")).find("trailing bytes"), std::string::npos);
  EXPECT_NE(pfm_error(scratch("").string()).find("is a folder"), std::string::npos);
}

TEST(RobustIo, WriteFileReportsAFullDevice) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    write_file("/dev/full", std::string(100000, 'x'));
    ADD_FAILURE() << "a write to a full device succeeded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed"), std::string::npos) << e.what();
  }
}

TEST(RobustIo, MessagesNameTheUserPath) {
  EXPECT_EQ(user_path("out/.metrics.json.tmp-123"), fs::path("out/metrics.json"));
  EXPECT_EQ(user_path(".flight.tmp-9/summary.json"), fs::path("flight/summary.json"));
  EXPECT_EQ(user_path("out/.m.json.tmp-12@node-3.cluster/x"), fs::path("out/m.json/x"));
  EXPECT_EQ(user_path("a/.b"), fs::path("a/.b"));
}

TEST(RobustIo, UncommittedStagedOutputLeavesNoFolder) {
  const fs::path dir = scratch("never");
  fs::remove_all(dir);
  {
    StagedOutput out(dir);
    out.write("a.txt", "a");
    EXPECT_TRUE(fs::exists(dir));
  }
  EXPECT_FALSE(fs::exists(dir));
  {
    StagedOutput out(dir);
    out.write("a.txt", "a");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "a.txt"));
  fs::remove_all(dir);
  // The folders made above it go too; a committed output keeps them.
  {
    StagedOutput out(dir / "b" / "c");
    out.write("a.txt", "a");
  }
  EXPECT_FALSE(fs::exists(dir));
  {
    StagedOutput out(dir / "b" / "c");
    out.write("a.txt", "a");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "b" / "c" / "a.txt"));
  fs::remove_all(dir);
}

TEST(RobustIo, YamlTypeErrorsNameKeyAndType) {
  const YAML::Node n = load_yaml_string("seed: abc\n", "w.yml");
  try {
    yaml_as<std::uint64_t>(n["seed"], "w.yml", "seed", "an integer");
    ADD_FAILURE() << "abc read as an integer";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "w.yml:1: seed: expected an integer, got 'abc'");
  }
}

}  // namespace
}  // namespace thicket::core

namespace thicket::core {
namespace {

// The temporary folder of a run killed with -9 is removed by the next run into that target;
// one of a process still running is left alone.
TEST(RobustIo, StaleStagedFoldersOfDeadProcessesAreRemoved) {
  const fs::path parent = scratch("stale");
  fs::remove_all(parent);
  fs::create_directories(parent);
  const pid_t child = pid_of_no_process();
  ASSERT_GT(child, 0);
  const fs::path dead = parent / (".out.tmp-" + std::to_string(child));
  const fs::path alive = parent / (".out.tmp-" + std::to_string(getppid()));
  const fs::path other = parent / (".other.tmp-" + std::to_string(child));
  // Tagged with a host: this host's dead owner is known to be gone, another host's never is
  // (a shard on another machine sharing the folder may still be writing it).
  const std::string tag = std::to_string(child) + "@";
  const fs::path dead_here = parent / (".out.tmp-" + tag + host_name());
  const fs::path elsewhere = parent / (".out.tmp-" + tag + "another-host");
  for (const auto& p : {dead, alive, other, dead_here, elsewhere}) {
    fs::create_directories(p / "frames");
  }
  {
    StagedFolder f(parent / "out", "manifest.json");
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_FALSE(fs::exists(dead_here));
    EXPECT_TRUE(fs::exists(alive));
    EXPECT_TRUE(fs::exists(elsewhere));
    EXPECT_TRUE(fs::exists(other));  // another target's
    EXPECT_EQ(f.path().filename().string(), ".out.tmp-" + process_tag());
  }
  fs::remove_all(parent);
}

}  // namespace
}  // namespace thicket::core

namespace thicket::core {
namespace {

TEST(RobustIo, AFolderWhereAFileIsExpectedIsNamedSo) {
  const fs::path dir = scratch("a_folder");
  fs::create_directories(dir);
  try {
    load_yaml_file(dir.string(), "world file");
    ADD_FAILURE() << "a folder was read as YAML";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ": is a folder, not a world file");
  }
}

// A device, a pipe or a link at an output's name is refused, and left as it was: the rename
// would have put a regular file in its place (as root, --out /dev/null would have replaced
// the device).
TEST(RobustIo, AnOutputOverADevicePipeOrLinkIsRefusedAndLeftAlone) {
  const fs::path dir = scratch("not_regular");
  fs::create_directories(dir);
  ASSERT_EQ(mkfifo((dir / "pipe").c_str(), 0600), 0);
  std::ofstream(dir / "target.txt") << "kept";
  fs::create_symlink(dir / "target.txt", dir / "link");
  for (const std::string name : {"pipe", "link"}) {
    StagedOutput out(dir);
    try {
      out.write(name, "new");
      out.commit();
      ADD_FAILURE() << name << " was replaced";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir / "pipe")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link")));
  std::ifstream in(dir / "target.txt");
  std::string text;
  in >> text;
  EXPECT_EQ(text, "kept");
  // A character device, where the test may see one.
  if (fs::is_character_file("/dev/null")) {
    StagedOutput out("/dev");
    EXPECT_THROW(out.stage("null"), InputError);
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
  }
}

}  // namespace
}  // namespace thicket::core

namespace thicket::core {
namespace {

// Staged files of a writer killed with -9 are removed by the next one staging that name;
// one of a process still running, and another name's, are left alone.
TEST(RobustIo, StaleStagedFilesOfDeadProcessesAreRemoved) {
  const fs::path dir = scratch("stale_files");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const pid_t child = pid_of_no_process();
  ASSERT_GT(child, 0);
  const fs::path dead = dir / (".a.pfm.tmp-" + std::to_string(child));
  const fs::path alive = dir / (".a.pfm.tmp-" + std::to_string(getppid()));
  const fs::path other = dir / (".b.pfm.tmp-" + std::to_string(child));
  const fs::path elsewhere = dir / (".a.pfm.tmp-" + std::to_string(child) + "@another-host");
  for (const auto& p : {dead, alive, other, elsewhere}) std::ofstream(p) << "partial";
  {
    StagedOutput out(dir);
    out.write("a.pfm", "x");
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_TRUE(fs::exists(alive));
    EXPECT_TRUE(fs::exists(elsewhere));  // another host's writer may still be at it
    EXPECT_TRUE(fs::exists(other));
    out.commit();
  }
  fs::remove_all(dir);
}

// A DurableFile writes what it is given, in pieces of any size, and a full device fails
// the write (or the close that flushes it) with the system's reason.
TEST(RobustIo, DurableFileStreamsAndReportsAFullDevice) {
  const fs::path p = scratch("durable.bin");
  std::string expected;
  {
    DurableFile f(p);
    for (int i = 0; i < 300; ++i) {
      const std::string piece(static_cast<std::size_t>(i * 97 % 20011),
                              static_cast<char>('a' + i % 26));
      f.write(piece);
      expected += piece;
    }
    const std::string big(3 << 20, 'z');  // larger than its buffer
    f.write(big);
    expected += big;
    f.close();
  }
  std::ifstream in(p, std::ios::binary);
  const std::string got((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected);
  fs::remove(p);
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  try {
    write_float_matrix("/dev/full", cv::Mat(64, 64, CV_32FC1, cv::Scalar(1.0f)));
    ADD_FAILURE() << "a matrix was written to a full device";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed (No space left on device)"),
              std::string::npos)
        << e.what();
  }
}

// An input beyond the bound is refused before it is read (a sparse file: no disk used).
TEST(InputFile, AFileOverTheBoundIsRefusedUnread) {
  const fs::path p = scratch("huge.csv");
  { std::ofstream(p) << "x"; }
  fs::resize_file(p, kMaxInputFileBytes + 1);
  try {
    read_input_file(p.string(), "stem map");
    ADD_FAILURE() << "read a file over the bound";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": larger than 1024 MiB: not a stem map");
  }
  fs::resize_file(p, 3);
  EXPECT_EQ(read_input_file(p.string(), "stem map"), std::string("x\0\0", 3));
  fs::remove(p);
}

}  // namespace
}  // namespace thicket::core
