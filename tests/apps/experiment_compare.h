// Helpers of the experiment tests: results.json and results.csv with the wall-time measures
// left out (the only values that differ between two experiments of one plan).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace thicket::app::cli {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Wall-clock measures differ between any two runs; everything else must not.
inline bool is_timing(const std::string& key) {
  return key == "timing" || key == "realtime_factor" || key == "wall_s" ||
         key.find("_ms_p") != std::string::npos;
}

inline nlohmann::json without_timing(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!is_timing(it.key())) out[it.key()] = without_timing(it.value());
    }
    return out;
  }
  if (j.is_array()) {
    for (auto& v : j) v = without_timing(v);
  }
  return j;
}

// The fields of one CSV line (quoted fields may hold commas; no field spans lines here).
inline std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  return fields;
}

// results.csv without its timing columns.
inline std::string csv_without_timing(const std::filesystem::path& p) {
  std::istringstream in(read_text(p));
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = csv_fields(line);
    if (keep.empty()) {
      for (const auto& f : fields) {
        const auto dot = f.rfind('.');
        keep.push_back(!is_timing(dot == std::string::npos ? f : f.substr(dot + 1)));
      }
    }
    EXPECT_EQ(fields.size(), keep.size()) << line;
    for (std::size_t i = 0; i < fields.size() && i < keep.size(); ++i) {
      if (keep[i]) out += fields[i] + ",";
    }
    out += "\n";
  }
  return out;
}

// table.md without its wall-time rows (the realtime factor).
inline std::string table_without_timing(const std::filesystem::path& p) {
  std::istringstream in(read_text(p));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("ealtime") == std::string::npos) out += line + "\n";
  }
  return out;
}

}  // namespace thicket::app::cli
