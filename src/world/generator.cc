#include "thicket/world/generator.h"

#include <cmath>
#include <map>

#include "thicket/core/config.h"

namespace thicket::world {
namespace {

// E[pi (r1 + r2 + gap)^2] for independent radii, from the first two moments of r.
double mean_exclusion_area(double mean_r, double mean_r2, double gap) {
  return core::kPi * (2 * mean_r2 + 2 * mean_r * mean_r + 4 * gap * mean_r + gap * gap);
}

}  // namespace

void describe(core::ConfigSchema& s, const std::string& p, ForestGeneratorOptions& o) {
  s.add(p + ".density_per_m2", &o.density_per_m2, "1/m^2",
        "trees per square metre (1/36 high clutter, 1/144 low)")
      .min(0, true)
      .max(1);
  s.add(p + ".min_gap_m", &o.min_gap_m, "m", "free space kept between two trunks").min(0);
  s.add(p + ".thin_share", &o.thin_share, "", "share of thin trees").min(0).max(1);
  s.add(p + ".thin_dbh_min_m", &o.thin_dbh_min_m, "m", "smallest diameter of a thin tree")
      .min(0.01);
  s.add(p + ".thin_dbh_max_m", &o.thin_dbh_max_m, "m", "largest diameter of a thin tree").min(0.01);
  s.add(p + ".large_dbh_median_m", &o.large_dbh_median_m, "m",
        "median diameter of the other trees (log-normal)")
      .min(0.05);
  s.add(p + ".large_dbh_sigma", &o.large_dbh_sigma, "", "standard deviation of log(diameter)")
      .min(0)
      .max(1.5);
  s.add(p + ".dbh_max_m", &o.dbh_max_m, "m", "no diameter exceeds this").min(0.05).max(3);
  s.add(p + ".tile_m", &o.tile_m, "m", "side of the lazily generated tiles").min(2).max(100);
  s.check(p + ".thin_dbh_max_m", "must be >= thin_dbh_min_m",
          [&o] { return o.thin_dbh_max_m >= o.thin_dbh_min_m; });
  s.check(p + ".tile_m", "must be at least twice (dbh_max_m + min_gap_m)",
          [&o] { return o.tile_m >= 2 * (o.dbh_max_m + o.min_gap_m); });
  s.check(p + ".density_per_m2", "is too high for the diameters and min_gap_m to fit",
          [&o] { return ForestGenerator::density_fits(o); });
}

bool ForestGenerator::density_fits(const ForestGeneratorOptions& opts) {
  return std::isfinite(ForestGenerator(Unchecked{}, opts, 0).candidate_density_per_m2());
}

ForestGenerator::ForestGenerator(const ForestGeneratorOptions& opts, std::uint64_t seed)
    : ForestGenerator(Unchecked{}, core::validated(opts, "world.generator"), seed) {}

ForestGenerator::ForestGenerator(Unchecked, const ForestGeneratorOptions& opts, std::uint64_t seed)
    : opts_(opts), seed_(seed) {
  // Moments of the radius from a fixed sample: deterministic and independent of `seed`.
  core::Rng rng(12345);
  double sum_r = 0, sum_r2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double r = 0.5 * sample_dbh(rng);
    sum_r += r, sum_r2 += r * r;
  }
  const double a = mean_exclusion_area(sum_r / n, sum_r2 / n, opts_.min_gap_m);
  // Matern II keeps lambda = (1 - exp(-lambda_p a)) / a; solve for lambda_p.
  const double x = opts_.density_per_m2 * a;
  candidate_density_ = x < 0.95 ? -std::log(1 - x) / a : INFINITY;
}

double ForestGenerator::sample_dbh(core::Rng& rng) const {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double d;
  if (u01(rng) < opts_.thin_share) {
    d = opts_.thin_dbh_min_m + (opts_.thin_dbh_max_m - opts_.thin_dbh_min_m) * u01(rng);
  } else {
    std::normal_distribution<double> n(std::log(opts_.large_dbh_median_m), opts_.large_dbh_sigma);
    d = std::exp(n(rng));
  }
  return std::min(d, opts_.dbh_max_m);
}

std::vector<ForestGenerator::Candidate> ForestGenerator::candidates(long ti, long tj) const {
  core::Rng rng(core::hash_cell(seed_, ti, tj));
  std::poisson_distribution<int> count(candidate_density_ * opts_.tile_m * opts_.tile_m);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = count(rng);
  std::vector<Candidate> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Candidate c;
    c.stem.xy_m = Vec2((ti + u01(rng)) * opts_.tile_m, (tj + u01(rng)) * opts_.tile_m);
    c.stem.dbh_m = sample_dbh(rng);
    c.mark = u01(rng);
    // Id packs the tile and the index; never all ones (kGroundId).
    c.stem.id = (static_cast<std::uint64_t>(ti & 0xFFFFF) << 40) |
                (static_cast<std::uint64_t>(tj & 0xFFFFF) << 20) | static_cast<std::uint64_t>(k);
    out.push_back(c);
  }
  return out;
}

std::vector<Stem> ForestGenerator::stems_in(const Rect& area) const {
  const long i0 = static_cast<long>(std::floor(area.min_x / opts_.tile_m));
  const long i1 = static_cast<long>(std::floor(area.max_x / opts_.tile_m));
  const long j0 = static_cast<long>(std::floor(area.min_y / opts_.tile_m));
  const long j1 = static_cast<long>(std::floor(area.max_y / opts_.tile_m));
  std::map<std::pair<long, long>, std::vector<Candidate>> cache;
  auto tile = [&](long i, long j) -> const std::vector<Candidate>& {
    auto it = cache.find({i, j});
    if (it == cache.end()) it = cache.emplace(std::make_pair(i, j), candidates(i, j)).first;
    return it->second;
  };
  std::vector<Stem> out;
  for (long i = i0; i <= i1; ++i) {
    for (long j = j0; j <= j1; ++j) {
      for (const Candidate& c : tile(i, j)) {
        if (!area.contains(c.stem.xy_m)) continue;
        bool kept = true;
        for (long a = i - 1; a <= i + 1 && kept; ++a) {
          for (long b = j - 1; b <= j + 1 && kept; ++b) {
            for (const Candidate& o : tile(a, b)) {
              if (o.stem.id == c.stem.id || o.mark > c.mark) continue;
              const double need = 0.5 * (c.stem.dbh_m + o.stem.dbh_m) + opts_.min_gap_m;
              if ((o.stem.xy_m - c.stem.xy_m).squaredNorm() < need * need) {
                kept = false;
                break;
              }
            }
          }
        }
        if (kept) out.push_back(c.stem);
      }
    }
  }
  return out;
}

}  // namespace thicket::world
