// Outputs that would replace what a command reads (thicket/core/output.h).
#include <filesystem>

#include "thicket/core/errors.h"
#include "thicket/core/output.h"

namespace thicket::core {
namespace fs = std::filesystem;

namespace {

// `p` made absolute and free of links where it exists (lexically normal where it does not).
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : r;
}

}  // namespace

bool path_within(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = fs::absolute(inner).lexically_normal().lexically_relative(
      fs::absolute(outer).lexically_normal());
  return !rel.empty() && *rel.begin() != "..";
}

void refuse_output_over_inputs(const std::string& out, const std::vector<NamedInput>& inputs,
                               const std::string& out_flag) {
  std::error_code ec;
  const fs::path out_abs = resolved(out);
  for (const auto& [flag, path] : inputs) {
    if (path.empty() || !fs::exists(path, ec)) continue;
    const std::string what = out_flag + " " + out + ": ";
    const fs::path in_abs = resolved(path);
    if (in_abs == out_abs) {
      throw InputError(what + "is the input " + flag + "; choose another " + out_flag);
    }
    if (fs::is_directory(path, ec) && path_within(out_abs, in_abs)) {
      throw InputError(what + "is inside the input " + flag + " (" + path + "); choose another " +
                       out_flag);
    }
    // A folder output is replaced whole: an input inside it would go with it.
    if (path_within(in_abs, out_abs)) {
      throw InputError(what + "holds the input " + flag + " (" + path +
                       "), which its replacement would remove; choose another " + out_flag);
    }
  }
}

}  // namespace thicket::core
