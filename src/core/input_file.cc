#include "thicket/core/input_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "thicket/core/errors.h"

namespace thicket::core {

std::string read_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a folder, not a " + what);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the " + what);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": cannot read the " + what);
  return text;
}

}  // namespace thicket::core
