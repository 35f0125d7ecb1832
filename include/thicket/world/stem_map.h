// Stem maps: measured forest plots in the CSV format of ../shared/data/README.md:
// '#' comment lines, a header naming the columns (x_m, y_m, dbh_m required; height_m
// optional, others ignored), then one stem a line. Also as spreadsheets and R write them:
// RFC 4180 quotes, names in any case, NA for a missing height, \r line ends, and a header
// separated by ';' (numbers then may take a decimal comma) or tabs.
//
// Real inventories list the stems of a multi-stemmed tree on lines of their own, often at
// one position (positions are rounded to 1 cm or 1 ft). Stems within merge_within_m of one
// another (linked in a chain: each within merge_within_m of another of the group) are
// merged into one tree: the basal areas add up (dbh = sqrt(d1^2 + d2^2 + ...)), the
// position is the basal-area-weighted mean, the height the largest given height (0 when
// no stem of the group gives one). The merged tree stands in the place of its first line,
// and a warning names the lines merged. In strict mode such stems are refused instead.
#pragma once

#include <string>
#include <vector>

#include "thicket/world/tree.h"

namespace thicket::core {
class ConfigSchema;
}

namespace thicket::world {

struct StemMapOptions {
  double merge_within_m = 0.1;  // stems this close are one multi-stem tree (0: same position)
  bool strict = false;          // refuse such stems (file and line) instead of merging them
};

void describe(core::ConfigSchema& schema, const std::string& prefix, StemMapOptions& opts);

struct StemMap {
  std::vector<Stem> stems;            // one a tree, ids 1, 2, ... in file order
  std::vector<std::string> warnings;  // what was done with untidy input ("merged ...")
};

// Reads a stem map; throws core::InputError naming the file, the line and what is wrong
// (missing column, not a number, non-finite or out of range, non-positive diameter or
// height; in strict mode, two stems within merge_within_m).
StemMap read_stem_map(const std::string& path, const StemMapOptions& opts = {});
// As read_stem_map, from text; `source` names it in messages.
StemMap parse_stem_map(const std::string& text, const std::string& source,
                       const StemMapOptions& opts = {});

}  // namespace thicket::world
