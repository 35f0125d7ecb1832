#include "thicket/core/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <type_traits>

#include "thicket/core/errors.h"
#include "thicket/core/yaml_file.h"

namespace thicket::core {
namespace {

// Shortest decimal that reads back to the same double.
std::string format_number(double v) {
  for (int precision = 6; precision < 17; ++precision) {
    std::ostringstream os;
    os.precision(precision);
    os << v;
    if (std::stod(os.str()) == v) return os.str();
  }
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

double parse_number(const std::string& text, const std::string& key, const std::string& where) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw ConfigError(key + " (" + where + "): expected a number, got '" + text + "'");
  }
  return v;
}

// Levenshtein distance of a and b, or `limit` once no alignment can stay below it.
std::size_t edit_distance(const std::string& a, const std::string& b, std::size_t limit) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t prev = row[0];
    row[0] = i;
    std::size_t row_min = row[0];
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t cur = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      row_min = std::min(row_min, row[j]);
      prev = cur;
    }
    if (row_min >= limit) return limit;
  }
  return std::min(row[b.size()], limit);
}

}  // namespace

std::string yaml_quoted(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

ConfigSchema::Entry::Entry(std::string key, Target target, std::string unit,
                           std::string description)
    : key_(std::move(key)),
      target_(target),
      unit_(std::move(unit)),
      description_(std::move(description)) {}

ConfigSchema::Entry& ConfigSchema::Entry::min(double v, bool exclusive) {
  min_ = {v, exclusive};
  return *this;
}
ConfigSchema::Entry& ConfigSchema::Entry::max(double v, bool exclusive) {
  max_ = {v, exclusive};
  return *this;
}
ConfigSchema::Entry& ConfigSchema::Entry::one_of(std::vector<std::string> choices) {
  choices_ = std::move(choices);
  return *this;
}
ConfigSchema::Entry& ConfigSchema::Entry::size(std::size_t n) {
  size_ = n;
  return *this;
}

std::string ConfigSchema::Entry::value_string() const {
  struct Visitor {
    std::string operator()(double* v) const { return format_number(*v); }
    std::string operator()(int* v) const { return std::to_string(*v); }
    std::string operator()(bool* v) const { return *v ? "true" : "false"; }
    std::string operator()(std::string* v) const { return *v; }
    std::string operator()(const EnumTarget& t) const { return t.get(); }
    std::string operator()(std::vector<double>* v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v->size(); ++i) s += (i ? ", " : "") + format_number((*v)[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, target_);
}

std::string ConfigSchema::Entry::rule_string() const {
  std::vector<std::string> parts;
  if (min_) parts.push_back((min_->second ? "> " : ">= ") + format_number(min_->first));
  if (max_) parts.push_back((max_->second ? "< " : "<= ") + format_number(max_->first));
  if (!choices_.empty()) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < choices_.size(); ++i) s += (i ? "|" : "") + choices_[i];
    parts.push_back(s);
  }
  if (size_) parts.push_back(std::to_string(*size_) + " values");
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? ", " : "") + parts[i];
  return out;
}

void ConfigSchema::Entry::assign(const std::string& text, bool is_sequence,
                                 const std::vector<std::string>& items, const std::string& where) {
  // Keep the old value, so that a rejected assignment changes nothing.
  // (An enum is set only to one of its names, and rules on it are its names: nothing to undo.)
  if (auto* t = std::get_if<EnumTarget>(&target_)) {
    if (is_sequence) {
      throw ConfigError(key_ + " (" + where + "): expected a single value, got a list");
    }
    if (!t->set(text)) {
      throw ConfigError(key_ + " = " + text + " (" + where + "): must be " + rule_string());
    }
    source_ = where;
    return;
  }
  using Value = std::variant<double, int, bool, std::string, std::vector<double>>;
  const auto restore = [](auto& target, const Value& old) {
    std::visit(
        [&old](auto& p) {
          if constexpr (std::is_pointer_v<std::decay_t<decltype(p)>>) {
            *p = std::get<std::decay_t<decltype(*p)>>(old);
          }
        },
        target);
  };
  const Value old = std::visit(
      [](const auto& p) -> Value {
        if constexpr (std::is_pointer_v<std::decay_t<decltype(p)>>) {
          return Value(*p);
        } else {
          return Value(0.0);
        }
      },
      target_);
  const std::string old_source = source_;
  try {
    assign_unchecked(text, is_sequence, items, where);
  } catch (...) {
    restore(target_, old);
    source_ = old_source;
    throw;
  }
}

void ConfigSchema::Entry::assign_unchecked(const std::string& text, bool is_sequence,
                                           const std::vector<std::string>& items,
                                           const std::string& where) {
  auto* seq = std::get_if<std::vector<double>*>(&target_);
  if (is_sequence != (seq != nullptr)) {
    throw ConfigError(key_ + " (" + where + "): expected " +
                      (seq ? "a list of numbers, e.g. [1, 2, 3]" : "a single value") + ", got " +
                      (is_sequence ? "a list" : "'" + text + "'"));
  }
  if (seq) {
    std::vector<double> values;
    for (const auto& item : items) values.push_back(parse_number(item, key_, where));
    **seq = values;
  } else if (auto* d = std::get_if<double*>(&target_)) {
    **d = parse_number(text, key_, where);
  } else if (auto* i = std::get_if<int*>(&target_)) {
    double v = parse_number(text, key_, where);
    if (v != std::floor(v) || std::abs(v) > 2e9) {
      throw ConfigError(key_ + " (" + where + "): expected an integer, got '" + text + "'");
    }
    **i = static_cast<int>(v);
  } else if (auto* b = std::get_if<bool*>(&target_)) {
    if (text == "true" || text == "True" || text == "yes" || text == "on") {
      **b = true;
    } else if (text == "false" || text == "False" || text == "no" || text == "off") {
      **b = false;
    } else {
      throw ConfigError(key_ + " (" + where + "): expected true or false, got '" + text + "'");
    }
  } else if (auto* s = std::get_if<std::string*>(&target_)) {
    **s = text;
  }
  source_ = where;
  if (auto broken = broken_rule()) {
    throw ConfigError(key_ + " = " + value_string() + " (" + where + "): must be " + *broken);
  }
}

std::optional<std::string> ConfigSchema::Entry::broken_rule() const {
  std::vector<double> numbers;
  if (auto* d = std::get_if<double*>(&target_)) numbers.push_back(**d);
  if (auto* i = std::get_if<int*>(&target_)) numbers.push_back(**i);
  if (auto* v = std::get_if<std::vector<double>*>(&target_)) {
    numbers = **v;
    if (size_ && numbers.size() != *size_) return std::to_string(*size_) + " values";
  }
  for (double x : numbers) {
    if (min_ && (min_->second ? !(x > min_->first) : !(x >= min_->first))) return rule_string();
    if (max_ && (max_->second ? !(x < max_->first) : !(x <= max_->first))) return rule_string();
  }
  if (auto* s = std::get_if<std::string*>(&target_); s && !choices_.empty()) {
    if (std::find(choices_.begin(), choices_.end(), **s) == choices_.end()) return rule_string();
  }
  if (auto* t = std::get_if<EnumTarget>(&target_)) {
    // A value outside the enum's names (e.g. static_cast from a bad integer).
    if (std::find(choices_.begin(), choices_.end(), t->get()) == choices_.end()) {
      return rule_string();
    }
  }
  return std::nullopt;
}

ConfigSchema::Entry& ConfigSchema::add(const std::string& key, Target target, std::string unit,
                                       std::string description) {
  entries_.emplace_back(key, target, std::move(unit), std::move(description));
  return entries_.back();
}

void ConfigSchema::check(std::string key, std::string rule, std::function<bool()> holds) {
  checks_.push_back({std::move(key), std::move(rule), std::move(holds)});
}

ConfigSchema::Entry* ConfigSchema::find(const std::string& key) {
  for (auto& e : entries_) {
    if (e.key() == key) return &e;
  }
  return nullptr;
}

std::string ConfigSchema::suggest(const std::string& key) const {
  std::string best;
  std::size_t best_d = 4;
  for (const auto& e : entries_) {
    // The length difference bounds the distance from below: most keys need no table.
    const std::size_t a = key.size(), b = e.key().size();
    if ((a > b ? a - b : b - a) >= best_d) continue;
    std::size_t d = edit_distance(key, e.key(), best_d);
    if (d < best_d) best_d = d, best = e.key();
  }
  return best.empty() ? "" : " (did you mean " + best + "?)";
}

void ConfigSchema::load_node(const YAML::Node& root, const std::string& source) {
  // Where each key was given: one key twice (nested, and dotted: "a: {b: 1}" and "a.b: 2")
  // is refused as the YAML parser refuses a repeated key.
  std::map<std::string, std::string> given;
  std::function<void(const YAML::Node&, const std::string&)> walk;
  walk = [&](const YAML::Node& node, const std::string& prefix) {
    if (node.IsNull() && prefix.empty()) return;
    if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        std::string name = it->first.as<std::string>();
        walk(it->second, prefix.empty() ? name : prefix + "." + name);
      }
      return;
    }
    std::string where = yaml_where(source, node);
    if (prefix.empty()) throw ConfigError(where + ": expected a mapping of keys at the top");
    Entry* e = find(prefix);
    if (!e) {
      bool is_section = std::any_of(entries_.begin(), entries_.end(), [&](const Entry& x) {
        return x.key().rfind(prefix + ".", 0) == 0;
      });
      throw ConfigError(prefix + " (" + where + "): " +
                        (is_section ? "is a section and needs a mapping of keys"
                                    : "unknown key" + suggest(prefix)));
    }
    if (const auto [at, fresh] = given.emplace(prefix, where); !fresh) {
      throw ConfigError(prefix + " (" + where + "): given twice (also at " + at->second + ")");
    }
    if (node.IsSequence()) {
      std::vector<std::string> items;
      for (const auto& item : node) {
        if (!item.IsScalar()) throw ConfigError(prefix + " (" + where + "): nested lists");
        items.push_back(item.as<std::string>());
      }
      e->assign("", true, items, where);
    } else if (node.IsScalar()) {
      e->assign(node.as<std::string>(), false, {}, where);
    } else {
      throw ConfigError(prefix + " (" + where + "): has no value");
    }
  };
  try {
    walk(root, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

void ConfigSchema::load_file(const std::string& path) {
  YAML::Node root;
  try {
    root = load_yaml_file(path, "configuration file");
  } catch (const ConfigError&) {
    throw;
  } catch (const InputError& e) {
    throw ConfigError(e.what());
  }
  load_node(root, path);
}

void ConfigSchema::load_string(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = load_yaml_string(yaml, source);
  } catch (const ConfigError&) {
    throw;
  } catch (const InputError& e) {
    throw ConfigError(e.what());
  }
  load_node(root, source);
}

void ConfigSchema::set(const std::string& assignment, const std::string& source) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(source + " " + assignment + ": expected key.path=value");
  }
  std::string key = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  Entry* e = find(key);
  if (!e) throw ConfigError(key + " (" + source + "): unknown key" + suggest(key));
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& ex) {
    throw ConfigError(key + " (" + source + "): cannot read value '" + text + "': " + ex.msg);
  }
  if (node.IsSequence()) {
    std::vector<std::string> items;
    for (const auto& item : node) {
      if (!item.IsScalar()) throw ConfigError(key + " (" + source + "): nested lists");
      items.push_back(item.as<std::string>());
    }
    e->assign(text, true, items, source);
  } else if (node.IsMap()) {
    throw ConfigError(key + " (" + source + "): expected a value, got a mapping");
  } else {
    e->assign(text, false, {}, source);
  }
}

void ConfigSchema::validate() const { validate(true); }

void ConfigSchema::validate_values() const { validate(false); }

void ConfigSchema::validate(bool name_sources) const {
  for (const auto& e : entries_) {
    if (auto broken = e.broken_rule()) {
      const std::string where = name_sources ? " (" + e.source() + ")" : "";
      throw ConfigError(e.key() + " = " + e.value_string() + where + ": must be " + *broken);
    }
  }
  for (const auto& c : checks_) {
    if (!c.holds()) {
      std::string source = "default";
      for (const auto& e : entries_) {
        if (e.key() == c.key) source = e.source();
      }
      const std::string where = name_sources ? " (" + source + ")" : "";
      throw ConfigError(c.key + where + ": " + c.rule);
    }
  }
}

std::string ConfigSchema::dump() const {
  std::ostringstream os;
  for (const auto& e : entries_) {
    const char* quote = e.is_string() ? "\"" : "";
    os << e.key() << " = " << quote << e.value_string() << quote;
    if (!e.unit().empty()) os << " [" << e.unit() << "]";
    os << "  # " << e.description();
    if (!e.rule_string().empty()) os << " (" << e.rule_string() << ")";
    if (e.source() != "default") os << " <" << e.source() << ">";
    os << "\n";
  }
  return os.str();
}

std::string ConfigSchema::dump_yaml(const std::string& prefix) const {
  // Keys split into their parts, each section placed where its first key was registered, so
  // that a section registered in pieces (perception, then sim, then perception again) is
  // written once: YAML refuses a repeated key.
  struct Row {
    std::vector<std::string> parts;
    std::vector<std::size_t> order;  // first appearance of each leading part of the key
    const Entry* entry;
  };
  std::map<std::string, std::size_t> first_seen;
  std::vector<Row> rows;
  for (const auto& e : entries_) {
    if (!prefix.empty() && e.key().rfind(prefix + ".", 0) != 0) continue;
    Row row{{}, {}, &e};
    std::stringstream ss(e.key());
    std::string path;
    for (std::string p; std::getline(ss, p, '.');) {
      path += (path.empty() ? "" : ".") + p;
      row.parts.push_back(p);
      row.order.push_back(first_seen.emplace(path, first_seen.size()).first->second);
    }
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return a.order < b.order; });
  std::ostringstream os;
  std::vector<std::string> open;  // sections currently open
  for (const Row& row : rows) {
    const auto& parts = row.parts;
    const Entry& e = *row.entry;
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      os << std::string(2 * i, ' ') << parts[i] << ":\n";
      open.push_back(parts[i]);
    }
    os << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": "
       << (e.is_string() ? yaml_quoted(e.value_string()) : e.value_string()) << "  # "
       << e.description();
    if (!e.unit().empty()) os << " [" << e.unit() << "]";
    if (!e.rule_string().empty()) os << " (" << e.rule_string() << ")";
    os << "\n";
  }
  return os.str();
}

}  // namespace thicket::core
