#include "thicket/world/point_cloud.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <tuple>
#include <unordered_set>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/core/input_file.h"
#include "thicket/core/output.h"
#include "thicket/core/random.h"
#include "thicket/world/limits.h"

namespace thicket::world {
namespace {

// ---- PLY header -------------------------------------------------------------------------

enum class Type : std::uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat, kDouble };

bool type_of(const std::string& name, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},     {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},   {"short", Type::kInt16},   {"int16", Type::kInt16},
      {"ushort", Type::kUint16}, {"uint16", Type::kUint16}, {"int", Type::kInt32},
      {"int32", Type::kInt32},   {"uint", Type::kUint32},   {"uint32", Type::kUint32},
      {"float", Type::kFloat},   {"float32", Type::kFloat}, {"double", Type::kDouble},
      {"float64", Type::kDouble}};
  for (const auto& [n, type] : names) {
    if (name == n) {
      t = type;
      return true;
    }
  }
  return false;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat:
      return 4;
    case Type::kDouble:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::kFloat;  // of the value, or of the list's items
  bool list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  bool ascii = true;
  std::vector<Element> elements;
  std::size_t vertex = 0;       // index into elements
  int xyz[3] = {-1, -1, -1};    // property indices of x, y, z in the vertex element
  std::size_t data_offset = 0;  // first byte after end_header's line
  int lines = 0;                // header lines, for ascii line numbers
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

Header parse_header(const std::string& bytes, const std::string& source) {
  Header h;
  std::size_t pos = 0;
  bool format_seen = false, ended = false;
  auto fail = [&](const std::string& what) {
    throw core::InputError(source + ":" + std::to_string(h.lines) + ": " + what);
  };
  while (pos < bytes.size()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string line = bytes.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(bytes.size(), eol + 1);
    ++h.lines;
    if (h.lines == 1) {
      if (line != "ply") {
        throw core::InputError(source + ": not a PLY file (its first line is not 'ply')");
      }
      continue;
    }
    const auto w = words(line);
    if (w.empty()) continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() < 2) fail("format line names no format");
      if (w[1] == "ascii") {
        h.ascii = true;
      } else if (w[1] == "binary_little_endian") {
        h.ascii = false;
      } else if (w[1] == "binary_big_endian") {
        fail("format binary_big_endian is not supported (ascii or binary_little_endian)");
      } else {
        fail("unknown format '" + w[1] + "' (ascii or binary_little_endian)");
      }
      format_seen = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) fail("expected 'element NAME COUNT'");
      char* end = nullptr;
      const unsigned long long n = std::strtoull(w[2].c_str(), &end, 10);
      if (*end != '\0' || w[2][0] == '-') fail("element " + w[1] + ": bad count '" + w[2] + "'");
      h.elements.push_back({w[1], n, {}});
    } else if (w[0] == "property") {
      if (h.elements.empty()) fail("property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        if (!type_of(w[2], p.count_type) || !type_of(w[3], p.type)) {
          fail("property list " + w[4] + ": unknown type");
        }
        if (p.count_type == Type::kFloat || p.count_type == Type::kDouble) {
          fail("property list " + w[4] + ": the count type must be an integer type");
        }
        p.name = w[4];
      } else if (w.size() == 3) {
        if (!type_of(w[1], p.type)) fail("property " + w[2] + ": unknown type '" + w[1] + "'");
        p.name = w[2];
      } else {
        fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
      }
      h.elements.back().properties.push_back(p);
    } else {
      fail("unknown header line '" + line + "'");
    }
  }
  if (h.lines == 0) {
    throw core::InputError(source + ": not a PLY file (its first line is not 'ply')");
  }
  if (!ended) throw core::InputError(source + ": PLY header has no end_header line");
  if (!format_seen) throw core::InputError(source + ": PLY header has no format line");
  h.data_offset = pos;
  for (const Element& e : h.elements) {
    if (e.count > 0 && e.properties.empty()) {
      throw core::InputError(source + ": PLY element " + e.name + " has " +
                             std::to_string(e.count) + " instances but no properties");
    }
  }
  auto vertex = std::find_if(h.elements.begin(), h.elements.end(),
                             [](const Element& e) { return e.name == "vertex"; });
  if (vertex == h.elements.end()) throw core::InputError(source + ": PLY has no vertex element");
  h.vertex = static_cast<std::size_t>(vertex - h.elements.begin());
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < vertex->properties.size(); ++i) {
      if (vertex->properties[i].name == axes[a]) h.xyz[a] = static_cast<int>(i);
    }
    if (h.xyz[a] < 0) {
      throw core::InputError(source + ": PLY vertex element has no property '" + axes[a] + "'");
    }
    const Property& p = vertex->properties[static_cast<std::size_t>(h.xyz[a])];
    if (p.list || (p.type != Type::kFloat && p.type != Type::kDouble)) {
      throw core::InputError(source + ": PLY vertex property '" + axes[a] +
                             "' must be float or double");
    }
  }
  return h;
}

// ---- PLY data ---------------------------------------------------------------------------

template <typename T>
T load_le(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    std::reverse(b, b + sizeof(T));
  }
  return v;
}

double load_value(const char* p, Type t) {
  switch (t) {
    case Type::kInt8:
      return static_cast<std::int8_t>(*p);
    case Type::kUint8:
      return static_cast<unsigned char>(*p);
    case Type::kInt16:
      return load_le<std::int16_t>(p);
    case Type::kUint16:
      return load_le<std::uint16_t>(p);
    case Type::kInt32:
      return load_le<std::int32_t>(p);
    case Type::kUint32:
      return load_le<std::uint32_t>(p);
    case Type::kFloat:
      return load_le<float>(p);
    case Type::kDouble:
      return load_le<double>(p);
  }
  return 0;
}

// Non-finite coordinates are refused, as everywhere else (world/limits.h): an invalid
// return marked NaN is the writer's to drop.
void add_point(PointCloud& cloud, const double xyz[3], const std::string& source) {
  if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
    std::ostringstream v;
    v << xyz[0] << " " << xyz[1] << " " << xyz[2];
    throw core::InputError(source + ": PLY vertex " + std::to_string(cloud.points.size()) +
                           ": a coordinate is not finite (" + v.str() +
                           "); drop invalid points before importing");
  }
  cloud.points.emplace_back(xyz[0], xyz[1], xyz[2]);
}

PointCloud read_binary(const std::string& bytes, const Header& h, const std::string& source) {
  PointCloud cloud;
  std::size_t pos = h.data_offset;
  const std::size_t n = bytes.size();
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const Element& el = h.elements[e];
    const bool is_vertex = e == h.vertex;
    auto truncated = [&](std::uint64_t i) {
      throw core::InputError(source + ": PLY data is truncated: " + el.name + " " +
                             std::to_string(i) + " of " + std::to_string(el.count) +
                             " ends past the end of the file");
    };
    // Every instance takes at least this many bytes: refuse absurd counts before reserving.
    std::size_t min_bytes = 0;
    for (const Property& p : el.properties) min_bytes += size_of(p.list ? p.count_type : p.type);
    if (min_bytes > 0 && el.count > (n - pos) / min_bytes) truncated((n - pos) / min_bytes);
    if (is_vertex) cloud.points.reserve(el.count);
    for (std::uint64_t i = 0; i < el.count; ++i) {
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const Property& p = el.properties[k];
        if (p.list) {
          const std::size_t cs = size_of(p.count_type);
          if (pos + cs > n) truncated(i);
          const double count = load_value(bytes.data() + pos, p.count_type);
          pos += cs;
          if (count < 0) {
            throw core::InputError(source + ": PLY " + el.name + " " + std::to_string(i) +
                                   ": negative list length");
          }
          const double skip = count * static_cast<double>(size_of(p.type));
          if (skip > static_cast<double>(n - pos)) truncated(i);
          pos += static_cast<std::size_t>(skip);
          continue;
        }
        const std::size_t s = size_of(p.type);
        if (pos + s > n) truncated(i);
        if (is_vertex) {
          for (int a = 0; a < 3; ++a) {
            if (h.xyz[a] == static_cast<int>(k)) xyz[a] = load_value(bytes.data() + pos, p.type);
          }
        }
        pos += s;
      }
      if (is_vertex) add_point(cloud, xyz, source);
    }
  }
  if (pos != n) {
    throw core::InputError(source + ": PLY has " + std::to_string(n - pos) +
                           " bytes after its last element (are the element counts right?)");
  }
  return cloud;
}

PointCloud read_ascii(const std::string& bytes, const Header& h, const std::string& source) {
  PointCloud cloud;
  std::size_t pos = h.data_offset;
  int line_no = h.lines;
  std::vector<double> values;
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const Element& el = h.elements[e];
    const bool is_vertex = e == h.vertex;
    if (is_vertex && el.count < bytes.size()) cloud.points.reserve(el.count);
    for (std::uint64_t i = 0; i < el.count; ++i) {
      // The next non-empty line holds instance i.
      std::string line;
      for (;;) {
        if (pos >= bytes.size()) {
          throw core::InputError(source + ": PLY data is truncated: " + el.name + " " +
                                 std::to_string(i) + " of " + std::to_string(el.count) +
                                 " is missing");
        }
        std::size_t eol = bytes.find('\n', pos);
        if (eol == std::string::npos) eol = bytes.size();
        line = bytes.substr(pos, eol - pos);
        pos = eol + 1;
        ++line_no;
        if (line.find_first_not_of(" \t\r") != std::string::npos) break;
      }
      auto fail = [&](const std::string& what) {
        throw core::InputError(source + ":" + std::to_string(line_no) + ": " + el.name + " " +
                               std::to_string(i) + ": " + what);
      };
      values.clear();
      const char* p = line.c_str();
      for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
        if (*p == '\0') break;
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r')) {
          const char* stop = p;
          while (*stop && *stop != ' ' && *stop != '\t' && *stop != '\r') ++stop;
          std::string what(1, '\'');  // built by appending: GCC 12 misreads "'" + string
          what.append(p, stop).append("' is not a number");
          fail(what);
        }
        values.push_back(v);
        p = end;
      }
      // Walk the properties over the values.
      std::size_t at = 0;
      double xyz[3] = {0, 0, 0};
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const Property& prop = el.properties[k];
        if (at >= values.size()) {
          fail("has " + std::to_string(values.size()) + " values, too few for its properties");
        }
        if (prop.list) {
          const double count = values[at++];
          if (count < 0 || count != std::floor(count)) fail("bad list length");
          at += static_cast<std::size_t>(count);
          if (at > values.size()) fail("list " + prop.name + " is shorter than its length");
          continue;
        }
        for (int a = 0; a < 3; ++a) {
          if (h.xyz[a] != static_cast<int>(k)) continue;
          // A float property holds a float: the text's nearest one.
          xyz[a] = prop.type == Type::kFloat ? static_cast<float>(values[at]) : values[at];
        }
        ++at;
      }
      if (at != values.size()) {
        fail("has " + std::to_string(values.size()) + " values, expected " + std::to_string(at));
      }
      if (is_vertex) add_point(cloud, xyz, source);
    }
  }
  const std::size_t rest = pos < bytes.size() ? bytes.find_first_not_of(" \t\r\n", pos) : pos;
  if (rest != std::string::npos && rest < bytes.size()) {
    throw core::InputError(source + ":" + std::to_string(line_no + 1) +
                           ": PLY data after its last element (are the element counts right?)");
  }
  return cloud;
}

// ---- point obstacles --------------------------------------------------------------------

struct KeyHash {
  std::size_t operator()(const std::tuple<long, long, long>& k) const {
    return static_cast<std::size_t>(
        core::hash_cell(std::get<2>(k), std::get<0>(k), std::get<1>(k)));
  }
};

long cell_of(double v, double size) { return static_cast<long>(std::floor(v / size)); }

}  // namespace

PointCloud parse_ply_points(const std::string& bytes, const std::string& source) {
  const Header h = parse_header(bytes, source);
  PointCloud cloud = h.ascii ? read_ascii(bytes, h, source) : read_binary(bytes, h, source);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    if (const std::string e = point_range_error(cloud.points[i]); !e.empty()) {
      throw core::InputError(source + ": PLY point " + std::to_string(i) + ": " + e);
    }
  }
  return cloud;
}

PointCloud read_ply_points(const std::string& path) {
  return parse_ply_points(core::read_input_file(path, "PLY file"), path);
}

void write_ply_points(const std::string& path, const std::vector<Vec3>& points, PlyFormat format,
                      bool doubles) {
  std::ostringstream out;
  const bool ascii = format == PlyFormat::kAscii;
  const char* type = doubles ? "double" : "float";
  out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
      << "comment thicket point cloud, metres, world frame (x forward, y left, z up)\n"
      << "element vertex " << points.size() << "\n"
      << "property " << type << " x\nproperty " << type << " y\nproperty " << type << " z\n"
      << "end_header\n";
  if (ascii) {
    out << std::setprecision(doubles ? 17 : 9);
    for (const Vec3& p : points) {
      if (doubles) {
        out << p.x() << " " << p.y() << " " << p.z() << "\n";
      } else {
        out << static_cast<float>(p.x()) << " " << static_cast<float>(p.y()) << " "
            << static_cast<float>(p.z()) << "\n";
      }
    }
  } else {
    auto put = [&](auto v) {
      char b[sizeof(v)];
      std::memcpy(b, &v, sizeof(v));
      if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(v));
      out.write(b, sizeof(v));
    };
    for (const Vec3& p : points) {
      for (int a = 0; a < 3; ++a) {
        if (doubles) {
          put(p[a]);
        } else {
          put(static_cast<float>(p[a]));
        }
      }
    }
  }
  core::write_file(path, out.str());
}

void describe(core::ConfigSchema& s, const std::string& p, PointObstacleOptions& o) {
  s.add(p + ".radius_m", &o.radius_m, "m",
        "each point is a vertical cylinder of this radius, twice as tall")
      .min(0, true)
      .max(1);
  s.add(p + ".merge_m", &o.merge_m, "m", "points in one cube of this side are one (0: keep all)")
      .min(0)
      .max(1);
  s.add(p + ".column_m", &o.column_m, "m",
        "points in one ground-plane column of this side are one obstacle")
      .min(0, true)
      .max(10);
  s.add(p + ".min_z_m", &o.min_z_m, "m", "points lower than this above the ground are dropped");
  s.add(p + ".cell_m", &o.cell_m, "m", "cell of the forest's spatial index").min(0.05).max(10);
}

Forest point_obstacle_forest(const std::vector<Vec3>& points, const PointObstacleOptions& o,
                             Ground ground) {
  if (!(o.radius_m > 0)) throw core::InputError("point obstacles: radius_m must be > 0");
  if (!(o.merge_m >= 0)) throw core::InputError("point obstacles: merge_m must be >= 0");
  if (!(o.column_m > 0)) throw core::InputError("point obstacles: column_m must be > 0");
  if (!(o.cell_m > 0)) throw core::InputError("point obstacles: cell_m must be > 0");

  // Drop ground and non-finite points, then merge points that share a cube.
  std::vector<Vec3> kept;
  kept.reserve(points.size());
  std::unordered_set<std::tuple<long, long, long>, KeyHash> cubes;
  for (const Vec3& p : points) {
    if (!p.allFinite() || p.z() < ground.height(p.x(), p.y()) + o.min_z_m) continue;
    if (o.merge_m > 0 && !cubes
                              .emplace(cell_of(p.x(), o.merge_m), cell_of(p.y(), o.merge_m),
                                       cell_of(p.z(), o.merge_m))
                              .second) {
      continue;
    }
    kept.push_back(p);
  }

  // Columns in (x, y) order; points in file order within one.
  struct Item {
    long cx, cy;
    std::uint32_t index;
  };
  std::vector<Item> items(kept.size());
  for (std::uint32_t i = 0; i < kept.size(); ++i) {
    items[i] = {cell_of(kept[i].x(), o.column_m), cell_of(kept[i].y(), o.column_m), i};
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return std::tie(a.cx, a.cy) < std::tie(b.cx, b.cy);
  });

  const double r = o.radius_m;
  std::vector<Tree> trees;
  trees.reserve(kept.size());
  std::uint64_t id = 0;
  for (std::size_t begin = 0; begin < items.size(); ++id) {
    std::size_t end = begin;
    Vec2 centroid = Vec2::Zero();
    while (end < items.size() && items[end].cx == items[begin].cx &&
           items[end].cy == items[begin].cy) {
      centroid += kept[items[end].index].head<2>();
      ++end;
    }
    centroid /= static_cast<double>(end - begin);
    double reach = 0;
    for (std::size_t k = begin; k < end; ++k) {
      reach = std::max(reach, (kept[items[k].index].head<2>() - centroid).norm());
    }
    for (std::size_t k = begin; k < end; ++k) {
      const Vec3& p = kept[items[k].index];
      Tree t;
      t.stem.id = id;
      t.stem.xy_m = p.head<2>();
      t.stem.dbh_m = 2 * (reach + r);
      t.stem.height_m = p.z() + r - ground.height(p.x(), p.y());
      t.trunk.a = p - Vec3(0, 0, r);
      t.trunk.b = p + Vec3(0, 0, r);
      t.trunk.radius_m = r;
      trees.push_back(std::move(t));
    }
    begin = end;
  }
  return Forest(std::move(trees), std::move(ground), o.cell_m);
}

Rect points_extent(const std::vector<Vec3>& points) {
  if (points.empty()) return {};
  Rect r{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& p : points) {
    r.min_x = std::min(r.min_x, p.x()), r.min_y = std::min(r.min_y, p.y());
    r.max_x = std::max(r.max_x, p.x()), r.max_y = std::max(r.max_y, p.y());
  }
  return r;
}

}  // namespace thicket::world
