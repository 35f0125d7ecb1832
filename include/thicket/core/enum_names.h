// Names of enum values, for configuration keys and files that store a mode as text. Each
// enum declares, in its own namespace, `const core::EnumNames<E>& enum_names(E);` (found by
// argument-dependent lookup); the names are then the only place its text is spelt.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "thicket/core/errors.h"

namespace thicket::core {

template <class E>
using EnumNames = std::vector<std::pair<std::string, E>>;

// "a|b|c".
template <class E>
std::string joined_names(const EnumNames<E>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? "|" : "") + names[i].first;
  return s;
}

// The name of `value` (its first name in enum_names).
template <class E>
const std::string& enum_name(E value) {
  for (const auto& [name, v] : enum_names(value)) {
    if (v == value) return name;
  }
  static const std::string unknown = "?";
  return unknown;
}

// The value named `text`; InputError "what: 'text' is not one of a|b" otherwise.
template <class E>
E enum_from_name(const std::string& text, const std::string& what) {
  const auto& names = enum_names(E{});
  for (const auto& [name, v] : names) {
    if (name == text) return v;
  }
  throw InputError(what + ": '" + text + "' is not one of " + joined_names(names));
}

}  // namespace thicket::core
