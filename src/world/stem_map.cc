#include "thicket/world/stem_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/input_file.h"
#include "thicket/world/limits.h"

namespace thicket::world {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// The fields of a CSV line separated by `sep` (RFC 4180: a field in double quotes may hold
// the separator, and "" is a quote in it), each trimmed of spaces outside the quotes; false
// for an unclosed quote.
bool split(const std::string& line, char sep, std::vector<std::string>& out) {
  out.clear();
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    const char c = i < line.size() ? line[i] : sep;
    if (quoted) {
      if (i == line.size()) return false;
      if (c != '"') {
        field += c;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        field += '"', ++i;
      } else {
        quoted = false;
      }
    } else if (c == sep) {
      out.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else if (c == '"' && trim(field).empty()) {
      field.clear();
      quoted = was_quoted = true;
    } else if (!was_quoted || (c != ' ' && c != '\t') || sep == '\t') {
      field += c;
      was_quoted = false;
    }
  }
  return true;
}

// A plain decimal number: digits, one point (or a comma, where `comma_point`), an exponent;
// no hex, inf or nan.
bool decimal(std::string f, bool comma_point, double& v) {
  if (comma_point) std::replace(f.begin(), f.end(), ',', '.');
  if (f.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  std::size_t used = 0;
  try {
    v = std::stod(f, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == f.size() && used > 0 && std::isfinite(v);
}

// R and spreadsheets write a missing value as NA (or leave the field empty).
bool missing(const std::string& f) { return f.empty() || f == "NA" || f == "na" || f == "N/A"; }

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The header's separator: a comma; else a semicolon (spreadsheets where the comma is the
// decimal point) or a tab, if the header has one and no comma.
char separator_of(const std::string& header) {
  if (header.find(',') != std::string::npos) return ',';
  if (header.find(';') != std::string::npos) return ';';
  if (header.find('\t') != std::string::npos) return '\t';
  return ',';
}

// Why a header without x_m may not have it: another encoding.
std::string header_hint(const std::string& line) {
  if (line.find('\0') != std::string::npos) return " (NUL bytes: UTF-16? save it as UTF-8)";
  return "";
}

constexpr double kSlackM = 1e-9;          // "within 0.1 m" holds for positions written 0.1 apart
constexpr std::size_t kGroupsNamed = 20;  // merged groups a warning lists by their lines
constexpr std::size_t kLinesNamed = 8;    // lines a warning lists of one group

std::size_t root(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

void describe(core::ConfigSchema& s, const std::string& p, StemMapOptions& o) {
  s.add(p + ".merge_within_m", &o.merge_within_m, "m",
        "stems this close are one multi-stem tree, basal areas added (0: same position only)")
      .min(0)
      .max(2);
  s.add(p + ".strict", &o.strict, "",
        "refuse stems within merge_within_m of each other (file and line) instead of merging");
}

StemMap parse_stem_map(const std::string& text, const std::string& source,
                       const StemMapOptions& opts) {
  core::validate(opts, "world.stem_map");
  const double within_m = opts.merge_within_m + kSlackM;
  const double cell_m = std::max(opts.merge_within_m, 1e-3);
  // Lines end in \n, \r\n or a lone \r (old Mac spreadsheets).
  std::string unix_text = text;
  for (std::size_t i = 0; i < unix_text.size(); ++i) {
    if (unix_text[i] == '\r' && (i + 1 == unix_text.size() || unix_text[i + 1] != '\n')) {
      unix_text[i] = '\n';
    }
  }
  std::istringstream in(unix_text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header, fields;
  char sep = ',';
  int col_x = -1, col_y = -1, col_dbh = -1, col_h = -1;
  std::vector<Stem> stems;
  std::vector<int> lines;           // of each stem
  std::vector<std::size_t> parent;  // union-find over stems within merge_within_m
  std::map<std::pair<long, long>, std::vector<std::size_t>> seen;  // grid cell -> stems
  auto fail = [&](const std::string& what) {
    throw core::InputError(source + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (header.empty()) sep = separator_of(t);
    if (!split(t, sep, fields)) fail("a quote (\") opens a field that the line does not close");
    if (header.empty()) {
      header = fields;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const int c = static_cast<int>(i);
        const std::string name = lower(header[i]);
        for (auto [known, col] : {std::pair{"x_m", &col_x},
                                  {"y_m", &col_y},
                                  {"dbh_m", &col_dbh},
                                  {"height_m", &col_h}}) {
          if (name != known) continue;
          if (*col >= 0) {
            fail(std::string("column '") + known + "' twice in the header (fields " +
                 std::to_string(*col + 1) + " and " + std::to_string(c + 1) + ")");
          }
          *col = c;
        }
      }
      for (auto [name, col] : {std::pair{"x_m", col_x}, {"y_m", col_y}, {"dbh_m", col_dbh}}) {
        if (col < 0) {
          fail(std::string("header lacks the required column '") + name + "'" + header_hint(t));
        }
      }
      continue;
    }
    if (fields.size() > header.size() &&
        std::any_of(fields.begin() + static_cast<std::ptrdiff_t>(header.size()), fields.end(),
                    [](const std::string& f) { return !f.empty(); })) {
      fail(std::to_string(fields.size()) + " fields, header has " + std::to_string(header.size()) +
           (sep == ',' ? " (a decimal comma? separate the fields by ';' then)" : ""));
    }
    auto number = [&](int col, const char* name) {
      if (col >= static_cast<int>(fields.size())) {
        fail(std::string("missing column '") + name + "' (" + std::to_string(fields.size()) +
             " fields, header has " + std::to_string(header.size()) + ")");
      }
      const std::string& f = fields[static_cast<std::size_t>(col)];
      if (missing(f)) {
        fail(std::string("no value in column '") + name + "'" +
             (f.empty() ? "" : " ('" + f + "')") +
             ": every stem needs x_m, y_m and dbh_m; give it one or remove the line");
      }
      double v = 0;
      if (!decimal(f, sep == ';', v))
        fail(std::string("column '") + name + "' is not a number: '" + f + "'");
      return v;
    };
    Stem s;
    const double x = number(col_x, "x_m");
    const double y = number(col_y, "y_m");
    s.xy_m = Vec2(x, y);
    s.dbh_m = number(col_dbh, "dbh_m");
    if (col_h >= 0 && col_h < static_cast<int>(fields.size()) &&
        !missing(fields[static_cast<std::size_t>(col_h)])) {
      s.height_m = number(col_h, "height_m");  // 0: from the allometry, as in world files
    }
    if (const std::string e = stem_range_error(s); !e.empty()) fail(e);
    const long cx = static_cast<long>(std::floor(s.xy_m.x() / cell_m));
    const long cy = static_cast<long>(std::floor(s.xy_m.y() / cell_m));
    const std::size_t self = stems.size();
    parent.push_back(self);
    for (long a = cx - 1; a <= cx + 1; ++a) {
      for (long b = cy - 1; b <= cy + 1; ++b) {
        auto it = seen.find({a, b});
        if (it == seen.end()) continue;
        for (std::size_t other : it->second) {
          if ((stems[other].xy_m - s.xy_m).norm() > within_m) continue;
          if (opts.strict) {
            std::ostringstream os;
            os << "two trees at one position (" << fields[static_cast<std::size_t>(col_x)] << ", "
               << fields[static_cast<std::size_t>(col_y)] << "): also on line " << lines[other]
               << " (strict: stems within " << opts.merge_within_m << " m are refused, not merged)";
            fail(os.str());
          }
          parent[root(parent, self)] = root(parent, other);
        }
      }
    }
    seen[{cx, cy}].push_back(self);
    stems.push_back(s);
    lines.push_back(line_no);
  }
  if (header.empty()) throw core::InputError(source + ": no header line (x_m,y_m,dbh_m)");
  if (stems.empty()) throw core::InputError(source + ": no trees: a header and no stem line");

  // Groups in the order of their first line; each becomes one tree.
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> group_of(stems.size(), stems.size());
  for (std::size_t i = 0; i < stems.size(); ++i) {
    std::size_t& g = group_of[root(parent, i)];
    if (g == stems.size()) {
      g = groups.size();
      groups.emplace_back();
    }
    groups[g].push_back(i);
  }
  StemMap out;
  std::size_t merged_stems = 0, merged_trees = 0;
  std::ostringstream named;
  for (const auto& group : groups) {
    Stem tree = stems[group.front()];
    if (group.size() > 1) {
      double basal = 0;  // sum of d^2, proportional to the basal area
      Vec2 weighted = Vec2::Zero();
      for (std::size_t i : group) {
        const double w = stems[i].dbh_m * stems[i].dbh_m;
        basal += w;
        weighted += w * stems[i].xy_m;
        tree.height_m = std::max(tree.height_m, stems[i].height_m);
      }
      tree.xy_m = weighted / basal;
      tree.dbh_m = std::sqrt(basal);
      std::ostringstream these;
      for (std::size_t k = 0; k < group.size() && k < kLinesNamed; ++k) {
        these << (k == 0 ? "" : "+") << lines[group[k]];
      }
      if (group.size() > kLinesNamed) these << "+" << group.size() - kLinesNamed << " more";
      if (const std::string e = stem_range_error(tree); !e.empty()) {
        std::ostringstream os;
        os << source << ": lines " << these.str() << ": " << group.size() << " stems within "
           << opts.merge_within_m << " m of one another, merged into one tree: " << e
           << " (world.stem_map.merge_within_m)";
        throw core::InputError(os.str());
      }
      merged_stems += group.size();
      if (merged_trees < kGroupsNamed) named << (merged_trees == 0 ? "" : ", ") << these.str();
      ++merged_trees;
    }
    tree.id = out.stems.size() + 1;
    out.stems.push_back(tree);
  }
  if (merged_trees > 0) {
    std::ostringstream w;
    w << source << ": merged " << merged_stems << " stems into " << merged_trees
      << (merged_trees == 1 ? " tree" : " trees") << " (within " << opts.merge_within_m
      << " m, world.stem_map.merge_within_m): lines " << named.str();
    if (merged_trees > kGroupsNamed) w << " and " << merged_trees - kGroupsNamed << " more";
    out.warnings.push_back(w.str());
  }
  return out;
}

StemMap read_stem_map(const std::string& path, const StemMapOptions& opts) {
  return parse_stem_map(core::read_input_file(path, "stem map"), path, opts);
}

}  // namespace thicket::world
