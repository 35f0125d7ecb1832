// An unbounded generated forest for flights of any length: a window of generated stems
// around the vehicle, rebuilt when the vehicle nears its edge. Stems come from the
// generator's seeded tiles, so a tree is the same whichever window holds it.
#pragma once

#include <memory>

#include "thicket/world/world_file.h"

namespace thicket::world {

struct StreamingForestOptions {
  double window_m = 160.0;  // side of the square window of trees kept around the vehicle
  double margin_m = 60.0;   // rebuild when the vehicle is closer than this to the window's edge
};

void describe(core::ConfigSchema& schema, const std::string& prefix, StreamingForestOptions& opts);

class StreamingForest {
 public:
  StreamingForest(const StreamingForestOptions& opts, const ForestGeneratorOptions& generator,
                  const TreeShapeOptions& shape, const GroundOptions& ground, std::uint64_t seed);

  // The forest around p (rebuilt only when p is within margin_m of the window's edge).
  const Forest& around(const Vec2& p);
  // The window's rectangle (valid after around()).
  const Rect& window() const { return window_; }
  int rebuilds() const { return rebuilds_; }

 private:
  StreamingForestOptions opts_;
  ForestGenerator generator_;
  WorldSpec spec_;
  Rect window_;
  std::unique_ptr<Forest> forest_;
  int rebuilds_ = 0;
};

}  // namespace thicket::world
