// Stem maps: measured forest plots in the CSV format of ../shared/data/README.md:
// '#' comment lines, a header naming the columns (x_m, y_m, dbh_m required; height_m
// optional, others ignored), then one tree a line.
#pragma once

#include <string>
#include <vector>

#include "thicket/world/tree.h"

namespace thicket::world {

// Reads a stem map; throws core::InputError naming the file, the line and what is wrong
// (missing column, not a number, non-positive diameter, two trees at one position).
std::vector<Stem> read_stem_map(const std::string& path);
// As read_stem_map, from text; `source` names it in messages.
std::vector<Stem> parse_stem_map(const std::string& text, const std::string& source);

}  // namespace thicket::world
