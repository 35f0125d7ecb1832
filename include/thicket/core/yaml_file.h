// Loading YAML with messages a user can act on. Every reader of a YAML file (configuration,
// trajectory library, world file, experiment plan) goes through here.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace thicket::core {

// "source:line" of a node (just "source" when the node has no position).
std::string yaml_where(const std::string& source, const YAML::Node& node);

// Parses the YAML file at `path`. Throws InputError "path: cannot open the <what>" when it
// cannot be read, "path:line: not valid YAML: <message>" when it does not parse, and
// "path:line: duplicate key 'k'" when a mapping repeats a key (yaml-cpp keeps both).
YAML::Node load_yaml_file(const std::string& path, const std::string& what = "file");

// As load_yaml_file, from text; `source` names it in messages.
YAML::Node load_yaml_string(const std::string& text, const std::string& source);

// node.as<T>(), or InputError "source:line: key: expected <type>, got 'text'".
[[noreturn]] void throw_yaml_type(const std::string& source, const YAML::Node& node,
                                  const std::string& key, const std::string& type);
template <class T>
T yaml_as(const YAML::Node& node, const std::string& source, const std::string& key,
          const std::string& type) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw_yaml_type(source, node, key, type);
  }
}

}  // namespace thicket::core
