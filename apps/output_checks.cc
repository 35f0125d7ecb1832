#include <filesystem>

#include "commands.h"
#include "thicket/core/errors.h"

namespace thicket::app {
namespace fs = std::filesystem;

void refuse_output_over_inputs(const std::string& out, const std::vector<NamedInput>& inputs,
                               const std::string& out_flag) {
  std::error_code ec;
  const fs::path out_abs = fs::weakly_canonical(fs::absolute(out, ec), ec);
  for (const auto& [flag, path] : inputs) {
    if (path.empty() || !fs::exists(path, ec)) continue;
    const std::string what = out_flag + " " + out + ": ";
    if (fs::equivalent(out, path, ec)) {
      throw core::InputError(what + "is the input " + flag + "; choose another " + out_flag);
    }
    if (fs::is_directory(path, ec)) {
      const fs::path in_abs = fs::weakly_canonical(fs::absolute(path, ec), ec);
      const auto rel = out_abs.lexically_relative(in_abs);
      if (!rel.empty() && *rel.begin() != "..") {
        throw core::InputError(what + "is inside the input " + flag + " (" + path +
                               "); choose another " + out_flag);
      }
    }
  }
}

}  // namespace thicket::app
