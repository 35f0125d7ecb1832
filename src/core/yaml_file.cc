#include "thicket/core/yaml_file.h"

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

void refuse_duplicate_keys(const YAML::Node& node, const std::string& source) {
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.IsScalar() && !seen.insert(it->first.Scalar()).second) {
        throw InputError(where_of(source, it->first.Mark()) + ": duplicate key '" +
                         it->first.Scalar() + "'");
      }
      refuse_duplicate_keys(it->second, source);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) refuse_duplicate_keys(item, source);
  }
}

YAML::Node parse(const std::string& text, const std::string& source) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where_of(source, e.mark) + ": not valid YAML: " + e.msg);
  }
  if (docs.size() > 1) {
    throw InputError(where_of(source, docs[1].Mark()) +
                     ": a second YAML document ('---'); a file holds one");
  }
  YAML::Node root = docs.empty() ? YAML::Node() : docs.front();
  refuse_duplicate_keys(root, source);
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
