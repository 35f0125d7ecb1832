#include "thicket/core/process_tag.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace thicket::core {

const std::string& host_name() {
  static const std::string name = [] {
    std::array<char, 256> buf{};
    std::string out;
    if (::gethostname(buf.data(), buf.size() - 1) == 0) out = buf.data();
    for (char& ch : out) {
      const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                      (ch >= '0' && ch <= '9') || ch == '.' || ch == '_' || ch == '-';
      if (!ok) ch = '_';
    }
    return out.empty() ? std::string("localhost") : out;
  }();
  return name;
}

std::string process_tag() { return std::to_string(::getpid()) + "@" + host_name(); }

bool tag_owner_gone(std::string_view tag) {
  const auto at = tag.find('@');
  const std::string_view pid = tag.substr(0, at);
  if (at != std::string_view::npos && tag.substr(at + 1) != host_name()) return false;
  if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != pid.npos) {
    return false;
  }
  const long id = std::atol(std::string(pid).c_str());
  if (id <= 0 || id == ::getpid()) return false;
  if (::kill(static_cast<pid_t>(id), 0) != 0) return errno == ESRCH;
  // A zombie has ended and only waits to be reaped, which a container's first process may
  // never do: its claims are gone too.
  std::ifstream stat("/proc/" + std::to_string(id) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), {});
  const auto name_end = text.rfind(')');  // the name may hold spaces and parentheses
  return name_end != std::string::npos && name_end + 2 < text.size() &&
         (text[name_end + 2] == 'Z' || text[name_end + 2] == 'X');
}

}  // namespace thicket::core
