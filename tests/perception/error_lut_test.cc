#include "thicket/perception/error_lut.h"

#include <gtest/gtest.h>

#include <random>

#include "thicket/core/config.h"
#include "thicket/core/errors.h"

namespace thicket::perception {
namespace {

// Predictions at whole metres 1..20 except 7; for each, 30 samples truly nearer (0.8 x) and
// 20 truly farther (1.25 x) and 5 exact.
struct Profile {
  std::vector<float> pred, truth;
};

Profile scaled_profile() {
  Profile p;
  for (int b = 1; b <= 20; ++b) {
    if (b == 7) continue;
    for (int i = 0; i < 30; ++i) p.pred.push_back(b), p.truth.push_back(0.8f * b);
    for (int i = 0; i < 20; ++i) p.pred.push_back(b), p.truth.push_back(1.25f * b);
    for (int i = 0; i < 5; ++i) p.pred.push_back(b), p.truth.push_back(b);
  }
  return p;
}

Eigen::Map<const Eigen::VectorXf> vec(const std::vector<float>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

TEST(ErrorLut, MeansOfTheNearerAndFartherSamples) {
  const Profile p = scaled_profile();
  const ErrorLut lut = ErrorLut::build(vec(p.pred), vec(p.truth));
  ASSERT_EQ(lut.bin_count(), 31);
  for (int b = 1; b <= 20; ++b) {
    if (b == 7) continue;
    EXPECT_EQ(lut.samples(b), 55);
    EXPECT_EQ(lut.near_samples(b), 30);
    EXPECT_EQ(lut.far_samples(b), 20);
    EXPECT_TRUE(lut.near_from_data(b));
    EXPECT_NEAR(lut.near(b), 0.8 * b, 1e-5);
    EXPECT_NEAR(lut.far(b), 1.25 * b, 1e-5);
    // The nearest bin is used for the whole metre around it.
    EXPECT_NEAR(lut.near(b + 0.4), 0.8 * b, 1e-5);
    EXPECT_NEAR(lut.far(b - 0.49), 1.25 * b, 1e-5);
  }
}

TEST(ErrorLut, MeansWithinABinAreOverItsSamples) {
  // Bin 3 holds predictions 2.6 and 3.4; nearer truths 2.0 and 3.0, farther truth 4.0 and 5.0.
  const std::vector<float> pred = {2.6f, 3.4f, 2.6f, 3.4f, 3.0f};
  const std::vector<float> truth = {2.0f, 3.0f, 4.0f, 5.0f, 3.0f};
  ErrorLutOptions o;
  o.min_samples = 1;
  const ErrorLut lut = ErrorLut::build(vec(pred), vec(truth), o);
  EXPECT_EQ(lut.samples(3), 5);
  EXPECT_EQ(lut.near_samples(3), 2);
  EXPECT_EQ(lut.far_samples(3), 2);
  EXPECT_NEAR(lut.near_of_bin(3), 2.5, 1e-6);
  EXPECT_NEAR(lut.far_of_bin(3), 4.5, 1e-6);
  // Clamped to the prediction: a prediction of 2.6 has no nearer value above 2.6 (2.5 is
  // below), and far >= prediction.
  EXPECT_NEAR(lut.near(2.6), 2.5, 1e-6);
  EXPECT_NEAR(lut.far(3.4), 4.5, 1e-6);
}

TEST(ErrorLut, EmptyBinRule) {
  const Profile p = scaled_profile();
  const ErrorLut lut = ErrorLut::build(vec(p.pred), vec(p.truth));
  // Bin 7 is between bins with data: linear interpolation.
  EXPECT_EQ(lut.samples(7), 0);
  EXPECT_FALSE(lut.near_from_data(7));
  EXPECT_NEAR(lut.near(7), 0.5 * (0.8 * 6 + 0.8 * 8), 1e-5);
  EXPECT_NEAR(lut.far(7), 0.5 * (1.25 * 6 + 1.25 * 8), 1e-5);
  // Beyond the last bin with data (20): the ratio of bin 20 to its depth.
  EXPECT_NEAR(lut.near(25), 0.8 * 25, 1e-4);
  EXPECT_NEAR(lut.far(30), 1.25 * 30, 1e-4);
  // Beyond max_depth_m: the last bin; far is clamped to >= the prediction.
  EXPECT_NEAR(lut.near(45), 0.8 * 30, 1e-4);
  EXPECT_DOUBLE_EQ(lut.far(45), 45.0);
  // Below the first bin with data (1): ratio 0.8 gives 0 at bin 0; far is clamped to >= p.
  EXPECT_NEAR(lut.near_of_bin(0), 0.0, 1e-6);
  EXPECT_NEAR(lut.far(0.2), 0.2, 1e-6);

  // No nearer sample at all: near falls back to the prediction itself.
  const std::vector<float> pred = {5, 5, 5}, truth = {6, 7, 8};
  ErrorLutOptions o;
  o.min_samples = 1;
  const ErrorLut far_only = ErrorLut::build(vec(pred), vec(truth), o);
  EXPECT_DOUBLE_EQ(far_only.near(5.2), 5.2);
  EXPECT_NEAR(far_only.far(5.0), 7.0, 1e-6);
  EXPECT_NEAR(far_only.far(10.0), 14.0, 1e-5);  // ratio 7 / 5 of bin 5
  EXPECT_NEAR(far_only.far(3.0), 4.2, 1e-5);    // from above, the same ratio

  // Too few samples count as empty.
  o.min_samples = 4;
  const ErrorLut sparse = ErrorLut::build(vec(pred), vec(truth), o);
  EXPECT_FALSE(sparse.far_from_data(5));
  EXPECT_DOUBLE_EQ(sparse.far(5.0), 5.0);
}

TEST(ErrorLut, LinearLookupInterpolatesBetweenBinCentres) {
  const Profile p = scaled_profile();
  ErrorLutOptions o;
  o.lookup = LutLookup::kLinear;
  const ErrorLut lut = ErrorLut::build(vec(p.pred), vec(p.truth), o);
  EXPECT_NEAR(lut.near(3.25), 0.8 * 3.25, 1e-5);
  EXPECT_NEAR(lut.far(10.5), 1.25 * 10.5, 1e-5);
}

TEST(ErrorLut, NearNotAboveNominalNotAboveFar) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-2.0f, 40.0f), f(0.3f, 2.0f);
  std::vector<float> pred, truth;
  for (int i = 0; i < 3000; ++i) {
    pred.push_back(u(rng));
    truth.push_back(std::max(0.0f, pred.back() * f(rng)));
  }
  for (const LutLookup lookup : {LutLookup::kNearest, LutLookup::kLinear}) {
    ErrorLutOptions o;
    o.lookup = lookup;
    o.min_samples = 3;
    const ErrorLut lut = ErrorLut::build(vec(pred), vec(truth), o);
    std::vector<float> q;
    for (float v = -3.0f; v < 45.0f; v += 0.01f) q.push_back(v);
    const Interpretations in = lut.interpret(vec(q));
    ASSERT_EQ(in.nominal.size(), static_cast<Eigen::Index>(q.size()));
    for (std::size_t i = 0; i < q.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      EXPECT_EQ(in.nominal[k], q[i]);
      EXPECT_LE(in.near[k], in.nominal[k]) << q[i];
      EXPECT_GE(in.far[k], in.nominal[k]) << q[i];
    }
  }
}

TEST(ErrorLut, SaveAndLoad) {
  const Profile p = scaled_profile();
  const ErrorLut lut = ErrorLut::build(vec(p.pred), vec(p.truth));
  cv::FileStorage out(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  lut.write(out, "lut");
  const std::string text = out.releaseAndGetString();
  cv::FileStorage in(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  const ErrorLut back = ErrorLut::read(in["lut"]);
  ASSERT_EQ(back.bin_count(), lut.bin_count());
  EXPECT_EQ(back.lookup(), LutLookup::kNearest);
  for (int b = 0; b < lut.bin_count(); ++b) {
    EXPECT_EQ(back.near_of_bin(b), lut.near_of_bin(b));
    EXPECT_EQ(back.far_of_bin(b), lut.far_of_bin(b));
    EXPECT_EQ(back.samples(b), lut.samples(b));
    EXPECT_EQ(back.near_samples(b), lut.near_samples(b));
    EXPECT_EQ(back.far_samples(b), lut.far_samples(b));
  }
  for (float q = 0.0f; q < 35.0f; q += 0.37f) {
    EXPECT_EQ(back.near(q), lut.near(q));
    EXPECT_EQ(back.far(q), lut.far(q));
  }
  std::string broken = text;
  broken.replace(broken.find("far_m:"), 6, "fur_m:");
  cv::FileStorage bad(broken, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  try {
    ErrorLut::read(bad["lut"]);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing key 'far_m'"), std::string::npos) << e.what();
  }
}

TEST(ErrorLut, BadInputIsAnInputError) {
  const std::vector<float> a = {1, 2, 3}, b = {1, 2};
  EXPECT_THROW(ErrorLut::build(vec(a), vec(b)), core::InputError);
  EXPECT_THROW(ErrorLut::build(vec({}), vec({})), core::InputError);
  const std::vector<float> nan = {1, std::numeric_limits<float>::quiet_NaN(), 3};
  EXPECT_THROW(ErrorLut::build(vec(a), vec(nan)), core::InputError);
  ErrorLutOptions o;
  core::ConfigSchema schema;
  describe(schema, "perception.error_lut", o);
  EXPECT_THROW(schema.set("perception.error_lut.lookup=cubic"), core::ConfigError);
  schema.set("perception.error_lut.max_depth_m=20");
  EXPECT_EQ(o.max_depth_m, 20);
}

}  // namespace
}  // namespace thicket::perception
