// Strict configuration. Components keep plain options structs; a ConfigSchema binds their
// fields to dotted keys with a unit, a one-line description and rules. Loading YAML or a
// `--set key=value` then writes through the binding: an unknown key, a wrong type or a broken
// rule is a ConfigError naming the key, where it was set (file and line) and the rule.
#pragma once

#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "thicket/core/enum_names.h"

namespace YAML {
class Node;
}

namespace thicket::core {

// A string as a double-quoted YAML scalar (quotes and backslashes escaped).
std::string yaml_quoted(const std::string& s);

class ConfigSchema {
 public:
  // An enum field, read and written through its names.
  struct EnumTarget {
    std::vector<std::string> names;
    std::function<std::string()> get;
    std::function<bool(const std::string&)> set;  // false for an unknown name
  };
  using Target = std::variant<double*, int*, bool*, std::string*, std::vector<double>*, EnumTarget>;

  class Entry {
   public:
    Entry(std::string key, Target target, std::string unit, std::string description);
    Entry& min(double v, bool exclusive = false);     // value >= v (or > v)
    Entry& max(double v, bool exclusive = false);     // value <= v (or < v)
    Entry& one_of(std::vector<std::string> choices);  // string values
    Entry& size(std::size_t n);                       // number list of exactly n values

    const std::string& key() const { return key_; }
    const std::string& unit() const { return unit_; }
    const std::string& description() const { return description_; }
    const std::string& source() const { return source_; }
    std::string value_string() const;
    std::string rule_string() const;  // "> 0", "one of a|b", "" when free
    bool is_string() const {
      return std::holds_alternative<std::string*>(target_) ||
             std::holds_alternative<EnumTarget>(target_);
    }

   private:
    friend class ConfigSchema;
    void assign(const std::string& text, bool is_sequence, const std::vector<std::string>& items,
                const std::string& where);
    void assign_unchecked(const std::string& text, bool is_sequence,
                          const std::vector<std::string>& items, const std::string& where);
    std::optional<std::string> broken_rule() const;

    std::string key_;
    Target target_;
    std::string unit_;
    std::string description_;
    std::optional<std::pair<double, bool>> min_, max_;
    std::vector<std::string> choices_;
    std::optional<std::size_t> size_;
    std::string source_ = "default";
  };

  Entry& add(const std::string& key, Target target, std::string unit, std::string description);

  // An enum field, read and written as one of `names` (YAML, --set, dump); a bad value is a
  // ConfigError naming the key, where it was set and the choices.
  template <class E>
  Entry& add_enum(const std::string& key, E* field, EnumNames<E> names, std::string description) {
    EnumTarget t;
    for (const auto& n : names) t.names.push_back(n.first);
    t.get = [field, names] {
      for (const auto& [name, v] : names) {
        if (v == *field) return name;
      }
      return std::string("?");
    };
    t.set = [field, names](const std::string& text) {
      for (const auto& [name, v] : names) {
        if (name == text) return *field = v, true;
      }
      return false;
    };
    std::vector<std::string> choices = t.names;
    return add(key, std::move(t), "", std::move(description)).one_of(std::move(choices));
  }
  // As above, with the names the enum declares (`enum_names(E)` in its namespace).
  template <class E>
  Entry& add_enum(const std::string& key, E* field, std::string description) {
    return add_enum(key, field, enum_names(E{}), std::move(description));
  }

  // A rule across fields; `key` is the one named in the message.
  void check(std::string key, std::string rule, std::function<bool()> holds);

  // Reads a YAML file of nested mappings whose leaves are registered keys.
  void load_file(const std::string& path);
  // As load_file, from text; `source` names it in messages.
  void load_string(const std::string& yaml, const std::string& source);
  // As load_file, from a parsed (sub)tree whose leaves are keys relative to the schema.
  void load_node(const YAML::Node& root, const std::string& source);
  // "a.b.c=value": value is read as a YAML scalar or flow sequence ("[1, 2]").
  // `source` names where it came from in messages.
  void set(const std::string& assignment, const std::string& source = "--set");
  // Every rule; throws ConfigError for the first that is broken.
  void validate() const;
  // As validate(), for values set in code: the message names no source.
  void validate_values() const;

  // One line per key: key = value [unit] (rule) description.
  std::string dump() const;
  // The configuration as YAML, every key with a comment; reloads to the same values.
  std::string dump_yaml(const std::string& prefix = "") const;

  const std::deque<Entry>& entries() const { return entries_; }

 private:
  Entry* find(const std::string& key);
  std::string suggest(const std::string& key) const;

  std::deque<Entry> entries_;  // stable references for add()
  struct Check {
    std::string key, rule;
    std::function<bool()> holds;
  };
  std::vector<Check> checks_;
  void validate(bool name_sources) const;
};

// Checks options built in code against the rules their describe(schema, prefix, opts)
// declares (bounds, choices, cross-field checks), so that they meet the same rules as a
// YAML file: throws ConfigError "prefix.key = value: must be <rule>" for the first broken.
template <class T>
void validate(const T& opts, const std::string& prefix) {
  T copy = opts;  // describe() binds mutable references
  ConfigSchema schema;
  describe(schema, prefix, copy);
  schema.validate_values();
}

// validate(), then `opts`: for member initialiser lists that build from the options.
template <class T>
const T& validated(const T& opts, const std::string& prefix) {
  validate(opts, prefix);
  return opts;
}

}  // namespace thicket::core
