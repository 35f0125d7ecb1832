// Forest generator: homogeneous Poisson placement with overlap rejection (Matern type II
// hard-core thinning; Matern, "Spatial variation", 1960/1986, ch. 3), made lazily per square
// tile from a seeded hash so that the forest is unbounded and query-order independent.
// The candidate intensity is raised so that the density after thinning is the one asked.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thicket/core/random.h"
#include "thicket/world/tree.h"

namespace thicket::world {

struct ForestGeneratorOptions {
  double density_per_m2 = 1.0 / 36.0;  // trees per m^2 (paper: 1/36 high, 1/144 low clutter)
  double min_gap_m = 0.4;              // free space kept between two trunks
  double thin_share = 0.35;            // share of thin trees
  double thin_dbh_min_m = 0.06;        // thin trees: diameter uniform in [min, max]
  double thin_dbh_max_m = 0.18;
  double large_dbh_median_m = 0.35;  // other trees: log-normal diameter with this median
  double large_dbh_sigma = 0.35;     // ... and this standard deviation of log(diameter)
  double dbh_max_m = 1.0;            // no diameter exceeds this
  double tile_m = 8.0;               // side of the lazily generated tiles
};

void describe(core::ConfigSchema& schema, const std::string& prefix, ForestGeneratorOptions& opts);

// Axis-aligned rectangle in the ground plane.
struct Rect {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  double area() const { return (max_x - min_x) * (max_y - min_y); }
  bool contains(const Vec2& p) const {
    return p.x() >= min_x && p.x() < max_x && p.y() >= min_y && p.y() < max_y;
  }
};

class ForestGenerator {
 public:
  // Throws core::ConfigError for options that break their rules (keys world.generator.*).
  ForestGenerator(const ForestGeneratorOptions& opts, std::uint64_t seed);
  // Whether the candidates' intensity is finite: the density fits the diameters and gap.
  static bool density_fits(const ForestGeneratorOptions& opts);

  // Every stem whose base lies in `area`; the same stems, with the same ids, whatever
  // rectangle they are asked through.
  std::vector<Stem> stems_in(const Rect& area) const;
  // Intensity of the candidates before thinning.
  double candidate_density_per_m2() const { return candidate_density_; }
  const ForestGeneratorOptions& options() const { return opts_; }

 private:
  struct Candidate {
    Stem stem;
    double mark;
  };
  struct Unchecked {};
  ForestGenerator(Unchecked, const ForestGeneratorOptions& opts, std::uint64_t seed);
  std::vector<Candidate> candidates(long ti, long tj) const;
  double sample_dbh(core::Rng& rng) const;

  ForestGeneratorOptions opts_;
  std::uint64_t seed_;
  double candidate_density_ = 0;
};

}  // namespace thicket::world
