// The libFuzzer entry point of one harness (fuzz/harnesses.h), chosen at compile time by
// THICKET_FUZZ_HARNESS (fuzz/CMakeLists.txt builds one fuzzer a harness).
#include <cstddef>
#include <cstdint>

#include "fuzz/harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  thicket::fuzz::THICKET_FUZZ_HARNESS(data, size);
  return 0;
}
