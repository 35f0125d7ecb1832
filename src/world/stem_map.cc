#include "thicket/world/stem_map.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "thicket/core/errors.h"

namespace thicket::world {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(trim(f));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

constexpr double kSamePositionM = 0.01;  // trees closer than this stand at one position

}  // namespace

std::vector<Stem> parse_stem_map(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  int col_x = -1, col_y = -1, col_dbh = -1, col_h = -1;
  std::vector<Stem> stems;
  std::map<std::pair<long, long>, std::vector<std::pair<std::size_t, int>>>
      seen;  // cell -> (stem, line)
  auto fail = [&](const std::string& what) {
    throw core::InputError(source + ":" + std::to_string(line_no) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    auto fields = split(t);
    if (header.empty()) {
      header = fields;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const int c = static_cast<int>(i);
        if (header[i] == "x_m") col_x = c;
        if (header[i] == "y_m") col_y = c;
        if (header[i] == "dbh_m") col_dbh = c;
        if (header[i] == "height_m") col_h = c;
      }
      for (auto [name, col] : {std::pair{"x_m", col_x}, {"y_m", col_y}, {"dbh_m", col_dbh}}) {
        if (col < 0) fail(std::string("header lacks the required column '") + name + "'");
      }
      continue;
    }
    auto number = [&](int col, const char* name) {
      if (col >= static_cast<int>(fields.size()) || fields[static_cast<std::size_t>(col)].empty()) {
        fail(std::string("missing column '") + name + "' (" + std::to_string(fields.size()) +
             " fields, header has " + std::to_string(header.size()) + ")");
      }
      const std::string& f = fields[static_cast<std::size_t>(col)];
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(f, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != f.size() || used == 0 || !std::isfinite(v)) {
        fail(std::string("column '") + name + "' is not a number: '" + f + "'");
      }
      if (std::abs(v) > 1e7) fail(std::string("column '") + name + "' is out of range: " + f);
      return v;
    };
    Stem s;
    s.xy_m = Vec2(number(col_x, "x_m"), number(col_y, "y_m"));
    s.dbh_m = number(col_dbh, "dbh_m");
    if (s.dbh_m <= 0)
      fail("dbh_m must be positive, got " + fields[static_cast<std::size_t>(col_dbh)]);
    if (col_h >= 0 && col_h < static_cast<int>(fields.size()) &&
        !fields[static_cast<std::size_t>(col_h)].empty()) {
      s.height_m = number(col_h, "height_m");
      if (s.height_m <= 0) fail("height_m must be positive");
    }
    const long cx = static_cast<long>(std::floor(s.xy_m.x() / kSamePositionM));
    const long cy = static_cast<long>(std::floor(s.xy_m.y() / kSamePositionM));
    for (long a = cx - 1; a <= cx + 1; ++a) {
      for (long b = cy - 1; b <= cy + 1; ++b) {
        auto it = seen.find({a, b});
        if (it == seen.end()) continue;
        for (auto [idx, other_line] : it->second) {
          if ((stems[idx].xy_m - s.xy_m).norm() < kSamePositionM) {
            fail("two trees at one position (" + fields[static_cast<std::size_t>(col_x)] + ", " +
                 fields[static_cast<std::size_t>(col_y)] + "): also on line " +
                 std::to_string(other_line));
          }
        }
      }
    }
    seen[{cx, cy}].push_back({stems.size(), line_no});
    s.id = stems.size() + 1;
    stems.push_back(s);
  }
  if (header.empty()) throw core::InputError(source + ": no header line (x_m,y_m,dbh_m)");
  return stems;
}

std::vector<Stem> read_stem_map(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path + ": cannot open the stem map");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_stem_map(ss.str(), path);
}

}  // namespace thicket::world
