#include "thicket/core/yaml_file.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <vector>

#include "thicket/core/errors.h"
#include "thicket/core/input_file.h"

namespace thicket::core {
namespace {

std::string where_of(const std::string& source, const YAML::Mark& mark) {
  if (mark.line < 0) return source;
  return source + ":" + std::to_string(mark.line + 1);
}

// Nodes of a file as its readers walk it, aliases expanded: ten lines of nested aliases make
// 10^9 ("billion laughs"), which every walk below would then visit. Without aliases a file
// holds fewer nodes than bytes, so the bound is this many beyond its size.
constexpr std::size_t kMaxAliasNodes = 10'000'000;

void refuse_duplicate_keys(const YAML::Node& node, const std::string& source, std::size_t& visited,
                           std::size_t limit) {
  if (++visited > limit) {
    throw InputError(where_of(source, node.Mark()) + ": more than " + std::to_string(limit) +
                     " YAML nodes once its aliases are expanded (nested aliases?)");
  }
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.IsScalar() && !seen.insert(it->first.Scalar()).second) {
        throw InputError(where_of(source, it->first.Mark()) + ": duplicate key '" +
                         it->first.Scalar() + "'");
      }
      refuse_duplicate_keys(it->second, source, visited, limit);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) refuse_duplicate_keys(item, source, visited, limit);
  }
}

// The line (1-based) where a second document begins: content after a document marker ("---"
// or "..." at the start of a line) that follows content; 0 when there is none. Read from the
// text because yaml-cpp 0.7's LoadAll can loop forever on a damaged file (found by fuzz_plan).
int second_document_line(const std::string& text) {
  bool content = false, marker = false;
  int line_no = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    std::string rest = line;
    if ((line.rfind("---", 0) == 0 || line.rfind("...", 0) == 0) &&
        (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])))) {
      if (content) marker = true;
      rest = line.substr(3);
    }
    const std::size_t first = rest.find_first_not_of(" \t\r");
    if (first == std::string::npos || rest[first] == '#') continue;
    if (marker) return line_no;
    content = true;
  }
  return 0;
}

YAML::Node parse(const std::string& text, const std::string& source) {
  if (const int line = second_document_line(text)) {
    throw InputError(source + ":" + std::to_string(line) +
                     ": a second YAML document ('---'); a file holds one");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where_of(source, e.mark) + ": not valid YAML: " + e.msg);
  }
  std::size_t visited = 0;
  refuse_duplicate_keys(root, source, visited, kMaxAliasNodes + text.size());
  return root;
}

}  // namespace

std::string yaml_where(const std::string& source, const YAML::Node& node) {
  return where_of(source, node.Mark());
}

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  return parse(read_input_file(path, what), path);
}

void throw_yaml_type(const std::string& source, const YAML::Node& node, const std::string& key,
                     const std::string& type) {
  std::string got = "a list or mapping";
  if (node.IsScalar()) {
    got = "'" + node.Scalar().substr(0, 40) + "'";
  } else if (!node.IsDefined() || node.IsNull()) {
    got = "nothing";
  }
  throw InputError(where_of(source, node.Mark()) + ": " + key + ": expected " + type + ", got " +
                   got);
}

YAML::Node load_yaml_string(const std::string& text, const std::string& source) {
  return parse(text, source);
}

}  // namespace thicket::core
