// The held-out frames of depth training: stratified over clutter and illumination.
#include "thicket/experiment/training_split.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace thicket::experiment {
namespace {

// `worlds` forests of `per_world` frames, cycling densities, then illuminations (as dataset
// generation assigns them).
DatasetManifest manifest(int worlds, int per_world) {
  const std::vector<double> densities{0.03, 0.007};
  const std::vector<std::string> lights{"summer", "winter", "overcast", "low-sun"};
  DatasetManifest m;
  m.worlds = worlds;
  m.frames = worlds * per_world;
  for (int w = 0; w < worlds; ++w) {
    for (int i = 0; i < per_world; ++i) {
      m.frame_info.push_back({w, densities[w % 2], lights[(w / 2) % 4], 2.0});
    }
  }
  return m;
}

TEST(TrainingSplit, EveryDensityAndIlluminationIsHeldOutAndTrainedOn) {
  const DatasetManifest m = manifest(30, 10);  // 8 strata of 3 or 4 forests
  const auto held = held_out_frames(m);
  std::map<std::pair<double, std::string>, std::set<int>> held_worlds, train_worlds;
  for (int f = 0; f < m.frames; ++f) {
    const auto& i = m.frame_info[f];
    (held[f] ? held_worlds : train_worlds)[{i.density_per_m2, i.illumination}].insert(i.world);
  }
  EXPECT_EQ(held_worlds.size(), 8u);   // every stratum is held out ...
  EXPECT_EQ(train_worlds.size(), 8u);  // ... and trained on
  for (const auto& [stratum, worlds] : held_worlds) {
    EXPECT_EQ(worlds.size(), 1u) << stratum.second;  // a tenth of 3 or 4 forests: one
    for (int w : worlds) EXPECT_FALSE(train_worlds[stratum].count(w));  // whole forests
  }
  // The last forest of a stratum is the held-out one.
  EXPECT_TRUE(held[29 * 10]);
  EXPECT_FALSE(held[0]);
}

TEST(TrainingSplit, AOneForestStratumHoldsOutItsLastTenthOfFrames) {
  const DatasetManifest one = manifest(1, 50);
  const auto held = held_out_frames(one);
  for (int f = 0; f < 50; ++f) EXPECT_EQ(held[f], f >= 45) << f;
  // 40 forests: 5 per stratum, still one each; 200 forests: 25 per stratum, two each.
  for (const auto& [worlds, per_stratum] : {std::pair{40, 1}, std::pair{200, 2}}) {
    const DatasetManifest m = manifest(worlds, 2);
    const auto h = held_out_frames(m);
    long n = 0;
    for (bool b : h) n += b;
    EXPECT_EQ(n, 8L * per_stratum * 2) << worlds;
  }
}

}  // namespace
}  // namespace thicket::experiment
