// Every file of the fuzzers' seed corpora (fuzz/corpus/<harness>/) and of their regression
// corpora (fuzz/regressions/<harness>/: inputs that once crashed, hung or ran out of memory)
// through its harness, as `make test` runs it: none may escape with anything but the
// documented rejection. Seeds named ok-* must load and bad-* must be refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <string>
#include <vector>

#include "fuzz/harnesses.h"

namespace thicket::fuzz {

// The harness's name where GoogleTest prints a parameter.
void PrintTo(const NamedHarness& h, std::ostream* os) { *os << h.name; }

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class Corpus : public testing::TestWithParam<NamedHarness> {};

TEST_P(Corpus, EveryInputIsLoadedOrRefusedAsDocumented) {
  const NamedHarness& h = GetParam();
  const fs::path root = fs::path(THICKET_SOURCE_DIR) / "fuzz";
  const auto seeds = files_in(root / "corpus" / h.name);
  ASSERT_FALSE(seeds.empty()) << "no seed corpus for " << h.name;
  int ok_seeds = 0;
  for (const fs::path& dir : {root / "corpus" / h.name, root / "regressions" / h.name}) {
    for (const fs::path& f : files_in(dir)) {
      const std::string data = bytes_of(f);
      Outcome outcome = Outcome::kRejected;
      EXPECT_NO_THROW(outcome = h.run(reinterpret_cast<const std::uint8_t*>(data.data()),
                                      data.size()))
          << f;
      const std::string name = f.filename().string();
      if (name.rfind("ok-", 0) == 0) {
        EXPECT_EQ(outcome, Outcome::kAccepted) << f << " should load";
        ++ok_seeds;
      }
      if (name.rfind("bad-", 0) == 0) {
        EXPECT_EQ(outcome, Outcome::kRejected) << f;
      }
    }
  }
  EXPECT_GT(ok_seeds, 0) << "every seed corpus holds a valid input (ok-*)";
}

std::string name_of(const testing::TestParamInfo<NamedHarness>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Fuzz, Corpus, testing::ValuesIn(harnesses()), name_of);

}  // namespace
}  // namespace thicket::fuzz
