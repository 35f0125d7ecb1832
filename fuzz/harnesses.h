// libFuzzer harnesses for every loader of user input (issue: fuzzed loaders under
// sanitizers), as OSS-Fuzz projects write them: each takes arbitrary bytes, hands them to one
// loader (through a scratch file where the loader reads a path) and lets only the documented
// rejection, core::InputError or core::ConfigError, pass. Any other exception, a crash, a
// sanitizer report, a hang or a runaway allocation is a finding. Built into the fuzzers
// (fuzz_main.cc, make fuzz) and into the test that replays the corpora (tests/fuzz/).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace thicket::fuzz {

enum class Outcome { kAccepted, kRejected };

using Harness = Outcome (*)(const std::uint8_t* data, std::size_t size);

struct NamedHarness {
  const char* name;  // also the corpus folder: fuzz/corpus/<name>, fuzz/regressions/<name>
  Harness run;
};

Outcome stem_map(const std::uint8_t* data, std::size_t size);
Outcome world_yaml(const std::uint8_t* data, std::size_t size);
Outcome config_yaml(const std::uint8_t* data, std::size_t size);
Outcome plan(const std::uint8_t* data, std::size_t size);
Outcome pfm(const std::uint8_t* data, std::size_t size);
Outcome image(const std::uint8_t* data, std::size_t size);  // PNG, JPEG or TIFF
Outcome flo(const std::uint8_t* data, std::size_t size);
Outcome ply(const std::uint8_t* data, std::size_t size);
Outcome calib(const std::uint8_t* data, std::size_t size);
Outcome depth_model(const std::uint8_t* data, std::size_t size);
Outcome manifest(const std::uint8_t* data, std::size_t size);
Outcome matrix(const std::uint8_t* data, std::size_t size);

const std::vector<NamedHarness>& harnesses();

}  // namespace thicket::fuzz
