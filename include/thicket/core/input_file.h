// Reading a whole input file, with the messages every loader gives.
#pragma once

#include <string>

namespace thicket::core {

// The bytes of the file at `path`. Throws InputError "path: is a folder, not a <what>",
// "path: cannot open the <what>" or "path: cannot read the <what>".
std::string read_input_file(const std::string& path, const std::string& what);

}  // namespace thicket::core
