#include "thicket/world/streaming_forest.h"

#include "thicket/core/config.h"

namespace thicket::world {

void describe(core::ConfigSchema& s, const std::string& p, StreamingForestOptions& o) {
  s.add(p + ".window_m", &o.window_m, "m", "side of the window of trees kept around the vehicle")
      .min(20)
      .max(1000);  // 28,000 trees at the paper's high clutter; each rebuild generates them all
  s.add(p + ".margin_m", &o.margin_m, "m", "rebuild when the vehicle is this close to the edge")
      .min(5);
  s.check(p + ".margin_m", "must be less than window_m / 2",
          [&o] { return o.margin_m < o.window_m / 2; });
}

StreamingForest::StreamingForest(const StreamingForestOptions& opts,
                                 const ForestGeneratorOptions& generator,
                                 const TreeShapeOptions& shape, const GroundOptions& ground,
                                 std::uint64_t seed)
    : opts_(core::validated(opts, "world.streaming")), generator_(generator, seed) {
  spec_.seed = seed;
  spec_.source = "generator";
  spec_.ground = ground;
  spec_.tree_shape = shape;
}

const Forest& StreamingForest::around(const Vec2& p) {
  const bool inside = forest_ && p.x() - window_.min_x >= opts_.margin_m &&
                      window_.max_x - p.x() >= opts_.margin_m &&
                      p.y() - window_.min_y >= opts_.margin_m &&
                      window_.max_y - p.y() >= opts_.margin_m;
  if (!inside) {
    const double h = 0.5 * opts_.window_m;
    window_ = {p.x() - h, p.y() - h, p.x() + h, p.y() + h};
    spec_.extent = window_;
    spec_.stems = generator_.stems_in(window_);
    forest_ = std::make_unique<Forest>(build_forest(spec_));
    ++rebuilds_;
  }
  return *forest_;
}

}  // namespace thicket::world
