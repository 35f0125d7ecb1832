// The contract every feature group keeps (feature_group.h), checked once for all of them:
// its name and size, a finite and deterministic CV_32F block of grid.patch_count() rows and
// dims() columns, an InputError for a frame that is not the grid's size, and options checked
// by the rules their describe() declares.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <string>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"
#include "thicket/perception/flow_features.h"
#include "thicket/perception/hog_features.h"
#include "thicket/perception/laws_features.h"
#include "thicket/perception/radon_features.h"
#include "thicket/perception/structure_tensor_features.h"

namespace thicket::perception {
namespace {

struct HogCase {
  using Group = HogFeatures;
  using Options = HogOptions;
  static constexpr const char* kName = "hog";
  static constexpr int kRegionDims = 36;
  static void make_invalid(Options& o) { o.bins = 1; }
  static constexpr const char* kInvalidMessage = "perception.hog.bins = 1: must be >= 2, <= 36";
};

struct LawsCase {
  using Group = LawsFeatures;
  using Options = LawsOptions;
  static constexpr const char* kName = "laws";
  static constexpr int kRegionDims = 12;
  static void make_invalid(Options& o) { o.mean_window_px = 14; }
  static constexpr const char* kInvalidMessage = "perception.laws.mean_window_px: odd";
};

struct RadonCase {
  using Group = RadonFeatures;
  using Options = RadonOptions;
  static constexpr const char* kName = "radon";
  static constexpr int kRegionDims = 30;
  static void make_invalid(Options& o) { o.angles = 0; }
  static constexpr const char* kInvalidMessage =
      "perception.radon.angles = 0: must be >= 1, <= 180";
};

struct StructureTensorCase {
  using Group = StructureTensorFeatures;
  using Options = StructureTensorOptions;
  static constexpr const char* kName = "structure_tensor";
  static constexpr int kRegionDims = 11;
  static void make_invalid(Options& o) { o.min_trace = -1; }
  static constexpr const char* kInvalidMessage =
      "perception.structure_tensor.min_trace = -1: must be >= 0";
};

struct FlowCase {
  using Group = FlowFeatures;
  using Options = FlowOptions;
  static constexpr const char* kName = "flow";
  static constexpr int kRegionDims = 6;
  static void make_invalid(Options& o) { o.poly_n = 6; }
  static constexpr const char* kInvalidMessage = "perception.flow.poly_n: 5 or 7";
};

// A smooth random colour texture and the same shifted by (3, 1) px as the previous frame.
FeatureFrame textured_frame(int w, int h) {
  cv::Mat big(h + 8, w + 8, CV_8UC3);
  cv::RNG rng(17);
  rng.fill(big, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(big, big, cv::Size(0, 0), 1.5);
  const cv::Mat bgr = big(cv::Rect(4, 4, w, h)).clone();
  const cv::Mat prev = big(cv::Rect(1, 3, w, h)).clone();
  return make_feature_frame(prev, bgr);
}

template <class Case>
class FeatureGroupContract : public ::testing::Test {};

using Cases = ::testing::Types<HogCase, LawsCase, RadonCase, StructureTensorCase, FlowCase>;
TYPED_TEST_SUITE(FeatureGroupContract, Cases);

TYPED_TEST(FeatureGroupContract, NameAndSize) {
  const typename TypeParam::Group group;
  EXPECT_EQ(group.name(), TypeParam::kName);
  EXPECT_EQ(group.region_dims(), TypeParam::kRegionDims);
  EXPECT_EQ(group.dims(), kRegionCount * TypeParam::kRegionDims);
}

TYPED_TEST(FeatureGroupContract, ShapeFiniteAndDeterministic) {
  const PatchGrid grid(320, 240);
  const typename TypeParam::Group group;
  const FeatureFrame frame = textured_frame(320, 240);
  cv::Mat a, b;
  group.compute(frame, grid, a);
  group.compute(frame, grid, b);
  ASSERT_EQ(a.rows, grid.patch_count());
  ASSERT_EQ(a.cols, group.dims());
  ASSERT_EQ(a.type(), CV_32F);
  EXPECT_TRUE(cv::checkRange(a));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, cv::NORM_INF), 0.0);  // a textured frame gives some response
}

TYPED_TEST(FeatureGroupContract, FrameOfAnotherSizeIsAnInputError) {
  const typename TypeParam::Group group;
  cv::Mat out;
  EXPECT_THROW(group.compute(textured_frame(320, 240), PatchGrid(160, 120), out), core::InputError);
  EXPECT_THROW(group.compute(textured_frame(160, 128), PatchGrid(320, 240), out), core::InputError);
}

TYPED_TEST(FeatureGroupContract, DefaultOptionsAreValidAndABrokenRuleNamesItsKey) {
  using Options = typename TypeParam::Options;
  EXPECT_NO_THROW(typename TypeParam::Group{Options{}});
  Options bad;
  TypeParam::make_invalid(bad);
  try {
    typename TypeParam::Group group(bad);
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), TypeParam::kInvalidMessage);
  }
}

TYPED_TEST(FeatureGroupContract, TheConfigPathRefusesWhatTheConstructorRefuses) {
  using Options = typename TypeParam::Options;
  Options bad;
  TypeParam::make_invalid(bad);
  core::ConfigSchema bad_dump;
  describe(bad_dump, "group", bad);
  Options loaded;
  core::ConfigSchema schema;
  describe(schema, "group", loaded);
  EXPECT_THROW(
      {
        schema.load_string(bad_dump.dump_yaml(), "dump");
        schema.validate();
      },
      core::ConfigError);
  Options good, reloaded;
  core::ConfigSchema good_dump, fresh;
  describe(good_dump, "group", good);
  describe(fresh, "group", reloaded);
  fresh.load_string(good_dump.dump_yaml(), "dump");
  EXPECT_NO_THROW(fresh.validate());
  EXPECT_NO_THROW(typename TypeParam::Group{reloaded});
}

}  // namespace
}  // namespace thicket::perception
