#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "thicket/core/errors.h"
#include "thicket/core/opencv_threads.h"
#include "thicket/perception/depth_model.h"
#include "thicket/perception/feature_set.h"

namespace thicket::perception {
namespace {

// A textured 320x240 colour image, and the same shifted by two pixels (a frame later).
std::pair<cv::Mat, cv::Mat> textured_pair() {
  cv::Mat noise(240 + 4, 320 + 4, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, {0, 0}, 2.0);
  return {noise(cv::Rect(0, 2, 320, 240)).clone(), noise(cv::Rect(2, 2, 320, 240)).clone()};
}

const std::vector<std::string> kOneFrameGroups{"hog", "laws", "structure_tensor", "radon"};

TEST(FeatureExtractor, GroupsInParallelGiveTheSameRowsAsInTurn) {
  const auto [prev, cur] = textured_pair();
  const PatchGrid grid(320, 240);
  std::vector<std::string> groups = kOneFrameGroups;
  groups.push_back("flow");
  const FeatureExtractor ex(groups, {});
  const FeatureFrame frame = make_feature_frame(prev, cur);
  cv::Mat serial, parallel;
  std::vector<double> ms;
  {
    const core::OpenCvThreads one(0);
    serial = ex.compute(frame, grid);
  }
  {
    const core::OpenCvThreads two(2);
    parallel = ex.compute(frame, grid, &ms);
  }
  ASSERT_EQ(serial.size(), parallel.size());
  EXPECT_EQ(cv::norm(serial, parallel, cv::NORM_INF), 0.0);
  ASSERT_EQ(ms.size(), groups.size());
  for (double t : ms) EXPECT_GT(t, 0.0);  // every group ran and was timed
  // An error inside a group on a worker thread reaches the caller.
  const core::OpenCvThreads two(2);
  const cv::Mat small = cur(cv::Rect(0, 0, 160, 120)).clone();
  EXPECT_THROW(ex.compute(make_feature_frame(small, small), grid), core::InputError);
}

TEST(FeatureExtractor, GroupsOfOneFrameNeedNoPreviousImage) {
  const auto [prev, cur] = textured_pair();
  const PatchGrid grid(320, 240);
  const FeatureExtractor single(kOneFrameGroups, {});
  EXPECT_FALSE(single.uses_previous_frame());
  const cv::Mat a = single.compute(make_feature_frame(cur), grid);
  const cv::Mat b = single.compute(make_feature_frame(prev, cur), grid);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);  // the previous image changes nothing

  const FeatureExtractor with_flow({"hog", "flow"}, {});
  EXPECT_TRUE(with_flow.uses_previous_frame());
  EXPECT_THROW(with_flow.compute(make_feature_frame(cur), grid), core::InputError);
}

// A depth model of the hog group only, fitted to a synthetic law.
DepthModel hog_model() {
  const int dims = make_feature_group("hog", {})->dims();
  FeatureLayout layout{320, 240, 16, {{"hog", 0, dims}}};
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 1.0f);
  RowMatrixXf x(1200, dims);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = n(rng);
  const Eigen::VectorXf y = (0.3f * x.col(0).array() + 2.0f).exp().matrix();
  return DepthModel::train(layout, x.topRows(900), y.head(900), x.bottomRows(300), y.tail(300), {},
                           nullptr);
}

TEST(DepthPredictor, AModelWithoutFlowPredictsFromOneFrame) {
  const auto [prev, cur] = textured_pair();
  const DepthPredictor p(hog_model(), FeatureOptions{});
  EXPECT_FALSE(p.needs_frame_pairs());
  const DepthMaps one = p.predict(cv::Mat(), cur);
  const DepthMaps two = p.predict(prev, cur);
  ASSERT_EQ(one.nominal.size(), cv::Size(20, 15));
  EXPECT_EQ(cv::norm(one.nominal, two.nominal, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.far, two.far, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace thicket::perception
