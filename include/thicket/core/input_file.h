// Reading a whole input file, with the messages every loader gives.
#pragma once

#include <cstddef>
#include <string>

namespace thicket::core {

// Inputs (maps, images, configurations) larger than this are refused, not read into memory.
constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;

// The bytes of the file at `path`. Throws InputError "path: is a folder, not a <what>",
// "path: cannot open the <what>", "path: cannot read the <what>" or, beyond
// kMaxInputFileBytes (a device without end too), "path: larger than 1024 MiB: not a <what>".
std::string read_input_file(const std::string& path, const std::string& what);

}  // namespace thicket::core
