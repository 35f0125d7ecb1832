#include "thicket/core/input_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "thicket/core/errors.h"

namespace thicket::core {

std::string read_input_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a folder, not a " + what);
  }
  const auto too_large = [&] {
    return InputError(path + ": larger than " + std::to_string(kMaxInputFileBytes >> 20) +
                      " MiB: not a " + what);
  };
  if (std::filesystem::is_regular_file(path, ec) &&
      std::filesystem::file_size(path, ec) > kMaxInputFileBytes && !ec) {
    throw too_large();
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the " + what);
  std::string text;
  std::vector<char> buf(1 << 16);
  // In blocks, so that a device or pipe without end (/dev/zero) stops at the bound.
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
    text.append(buf.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxInputFileBytes) throw too_large();
  }
  if (in.bad()) throw InputError(path + ": cannot read the " + what);
  return text;
}

}  // namespace thicket::core
