#include "thicket/planning/fading_memory.h"

#include <algorithm>
#include <cmath>

#include "thicket/core/config.h"

namespace thicket::planning {

namespace {
constexpr std::size_t kMinCells = 1u << 16;  // the grid may always have this many cells
}  // namespace

void describe(core::ConfigSchema& s, const std::string& p, FadingMemoryOptions& o) {
  s.add(p + ".tau_s", &o.tau_s, "s", "time constant of the exponential decay of a point's score")
      .min(0, true);
  s.add(p + ".drop_below", &o.drop_below, "",
        "points whose score falls below this are deleted (a new point scores 1)")
      .min(0)
      .max(1);
  s.add(p + ".capacity", &o.capacity, "points", "most points kept; the oldest go first beyond it")
      .min(1);
  s.add(p + ".index_cell_m", &o.index_cell_m, "m", "side of a cell of the spatial index")
      .min(0.01)
      .max(100);
}

FadingMemory::FadingMemory(const FadingMemoryOptions& opts) : opts_(opts) {
  core::validate(opts_, "planning.memory");
}

void FadingMemory::add(const std::vector<core::Vec3>& p_local, double t_s, double weight) {
  if (t_s > now_s_) {
    now_s_ = t_s;
    rescore();
  }
  const double score = weight * std::exp(-(now_s_ - t_s) / opts_.tau_s);
  if (!(score >= opts_.drop_below)) return;
  for (const core::Vec3& p : p_local) {
    if (p.allFinite()) points_.push_back({p, t_s, weight, score});
  }
  const std::size_t cap = static_cast<std::size_t>(std::max(1, opts_.capacity));
  if (points_.size() > cap) {
    points_.erase(points_.begin(),
                  points_.begin() + static_cast<std::ptrdiff_t>(points_.size() - cap));
  }
  index_dirty_ = true;
}

void FadingMemory::update(double t_s) {
  if (t_s > now_s_) now_s_ = t_s;
  rescore();
}

void FadingMemory::clear() {
  points_.clear();
  index_dirty_ = true;
}

void FadingMemory::rescore() {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    MemoryPoint& q = points_[i];
    q.score = q.weight * std::exp(-(now_s_ - q.t_added_s) / opts_.tau_s);
    if (q.score >= opts_.drop_below) points_[kept++] = q;
  }
  points_.resize(kept);
  index_dirty_ = true;
}

void FadingMemory::ensure_index() const {
  if (!index_dirty_) return;
  index_dirty_ = false;
  sorted_.clear();
  cell_start_.clear();
  nx_ = ny_ = nz_ = 0;
  if (points_.empty()) return;
  core::Vec3 lo = points_.front().p_local, hi = lo;
  for (const MemoryPoint& q : points_) {
    lo = lo.cwiseMin(q.p_local);
    hi = hi.cwiseMax(q.p_local);
  }
  origin_ = lo;
  cell_m_ = opts_.index_cell_m;
  const double max_cells = std::max<double>(kMinCells, 8.0 * static_cast<double>(points_.size()));
  for (;;) {
    const core::Vec3 n = ((hi - lo) / cell_m_).array().floor() + 1.0;
    if (n.x() * n.y() * n.z() <= max_cells) {
      nx_ = static_cast<int>(n.x()), ny_ = static_cast<int>(n.y()), nz_ = static_cast<int>(n.z());
      break;
    }
    cell_m_ *= 1.5;  // a sparse, wide cloud: coarser cells
  }
  const auto cell_of = [&](const core::Vec3& p) {
    const core::Vec3 f = (p - origin_) / cell_m_;
    const int ix = std::clamp(static_cast<int>(f.x()), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>(f.y()), 0, ny_ - 1);
    const int iz = std::clamp(static_cast<int>(f.z()), 0, nz_ - 1);
    return (static_cast<std::size_t>(ix) * static_cast<std::size_t>(ny_) +
            static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(nz_) +
           static_cast<std::size_t>(iz);
  };
  const std::size_t cells =
      static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * static_cast<std::size_t>(nz_);
  cell_start_.assign(cells + 1, 0);
  std::vector<std::uint32_t> cell_ids(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    cell_ids[i] = static_cast<std::uint32_t>(cell_of(points_[i].p_local));
    ++cell_start_[cell_ids[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(points_.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const core::Vec3 d = points_[i].p_local - origin_;
    sorted_[fill[cell_ids[i]]++] = {static_cast<float>(d.x()), static_cast<float>(d.y()),
                                    static_cast<float>(d.z()), static_cast<float>(points_[i].score),
                                    static_cast<std::uint32_t>(i)};
  }
}

namespace {

// Calls f(begin, end) for every run of sorted points in the cells that a ball of radius r
// around p (relative to the grid origin, in cells of side cell) can touch.
template <typename F>
void for_each_run(const core::Vec3& rel, double r, double cell, int nx, int ny, int nz,
                  const std::vector<std::uint32_t>& start, F&& f) {
  const auto range = [&](double c, int n, int& a, int& b) {
    a = std::max(0, static_cast<int>(std::floor((c - r) / cell)));
    b = std::min(n - 1, static_cast<int>(std::floor((c + r) / cell)));
    return a <= b;
  };
  int x0, x1, y0, y1, z0, z1;
  if (!range(rel.x(), nx, x0, x1) || !range(rel.y(), ny, y0, y1) || !range(rel.z(), nz, z0, z1)) {
    return;
  }
  for (int ix = x0; ix <= x1; ++ix) {
    for (int iy = y0; iy <= y1; ++iy) {
      const std::size_t base = (static_cast<std::size_t>(ix) * static_cast<std::size_t>(ny) +
                                static_cast<std::size_t>(iy)) *
                               static_cast<std::size_t>(nz);
      f(start[base + static_cast<std::size_t>(z0)], start[base + static_cast<std::size_t>(z1) + 1]);
    }
  }
}

}  // namespace

double FadingMemory::score_within(const core::Vec3& p_local, double radius_m) const {
  ensure_index();
  if (sorted_.empty() || !(radius_m >= 0)) return 0.0;
  const core::Vec3 rel = p_local - origin_;
  const float px = static_cast<float>(rel.x()), py = static_cast<float>(rel.y()),
              pz = static_cast<float>(rel.z());
  const float r2 = static_cast<float>(radius_m * radius_m);
  double total = 0;
  for_each_run(rel, radius_m, cell_m_, nx_, ny_, nz_, cell_start_,
               [&](std::uint32_t b, std::uint32_t e) {
                 float sum = 0;
                 for (std::uint32_t k = b; k < e; ++k) {
                   const IndexedPoint& q = sorted_[k];
                   const float dx = q.x - px, dy = q.y - py, dz = q.z - pz;
                   sum += (dx * dx + dy * dy + dz * dz <= r2) ? q.score : 0.0f;
                 }
                 total += sum;
               });
  return total;
}

std::vector<std::size_t> FadingMemory::indices_within(const core::Vec3& p_local,
                                                      double radius_m) const {
  ensure_index();
  std::vector<std::size_t> out;
  if (sorted_.empty() || !(radius_m >= 0)) return out;
  const core::Vec3 rel = p_local - origin_;
  const float px = static_cast<float>(rel.x()), py = static_cast<float>(rel.y()),
              pz = static_cast<float>(rel.z());
  const float r2 = static_cast<float>(radius_m * radius_m);
  for_each_run(rel, radius_m, cell_m_, nx_, ny_, nz_, cell_start_,
               [&](std::uint32_t b, std::uint32_t e) {
                 for (std::uint32_t k = b; k < e; ++k) {
                   const IndexedPoint& q = sorted_[k];
                   const float dx = q.x - px, dy = q.y - py, dz = q.z - pz;
                   if (dx * dx + dy * dy + dz * dz <= r2) out.push_back(q.index);
                 }
               });
  std::sort(out.begin(), out.end());
  return out;
}

double FadingMemory::score_within_brute_force(const core::Vec3& p_local, double radius_m) const {
  double total = 0;
  const double r2 = radius_m * radius_m;
  for (const MemoryPoint& q : points_) {
    if ((q.p_local - p_local).squaredNorm() <= r2) total += q.score;
  }
  return total;
}

std::vector<std::size_t> FadingMemory::indices_within_brute_force(const core::Vec3& p_local,
                                                                  double radius_m) const {
  std::vector<std::size_t> out;
  const double r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if ((points_[i].p_local - p_local).squaredNorm() <= r2) out.push_back(i);
  }
  return out;
}

}  // namespace thicket::planning
