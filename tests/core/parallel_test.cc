// core::parallel_for: every item once on any worker count, the first exception rethrown and
// no item started after it; core::OpenCvThreads restores the thread count; core::opencv_pull
// the same on OpenCV's threads, in order on one.
#include "thicket/core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "thicket/core/opencv_threads.h"

namespace thicket::core {
namespace {

TEST(ParallelFor, EveryItemOnceOnAnyWorkerCount) {
  for (int workers : {0, 1, 2, 7}) {
    std::vector<std::atomic<int>> hits(50);
    parallel_for(hits.size(), workers, [&](std::size_t i) { ++hits[i]; });
    for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i], 1) << workers << " " << i;
  }
  parallel_for(0, 4, [](std::size_t) { FAIL() << "no items"; });
}

TEST(ParallelFor, TheFirstErrorStopsTheRestAndIsRethrown) {
  std::atomic<int> started{0};
  EXPECT_THROW(parallel_for(1000, 1,
                            [&](std::size_t i) {
                              ++started;
                              if (i == 3) throw std::runtime_error("item 3");
                            }),
               std::runtime_error);
  EXPECT_EQ(started, 4);  // one worker: items 0..3, none after the failure
}

TEST(OpenCvThreads, RestoresTheCountOnLeavingTheScope) {
  const int before = cv::getNumThreads();
  {
    const OpenCvThreads more(before + 1);
    EXPECT_EQ(cv::getNumThreads(), before + 1);
  }
  EXPECT_EQ(cv::getNumThreads(), before);
}

TEST(OpenCvPull, EveryItemOnceOnOpenCvsThreadsInOrderOnOne) {
  for (int threads : {1, 2, 4}) {
    const OpenCvThreads scope(threads);
    std::vector<std::atomic<int>> hits(40);
    opencv_pull(static_cast<int>(hits.size()), [&](int i) { ++hits[static_cast<std::size_t>(i)]; });
    for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i], 1) << threads << " " << i;
  }
  const OpenCvThreads one(1);
  std::vector<int> order;
  opencv_pull(5, [&](int i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  opencv_pull(0, [](int) { FAIL() << "no items"; });
}

TEST(OpenCvPull, TheFirstErrorStopsTheRestAndIsRethrown) {
  const OpenCvThreads one(1);
  int started = 0;
  EXPECT_THROW(opencv_pull(100,
                           [&](int i) {
                             ++started;
                             if (i == 3) throw std::runtime_error("item 3");
                           }),
               std::runtime_error);
  EXPECT_EQ(started, 4);
  const OpenCvThreads two(2);
  EXPECT_THROW(opencv_pull(8,
                           [](int i) {
                             if (i == 5) throw std::runtime_error("item 5");
                           }),
               std::runtime_error);
}

}  // namespace
}  // namespace thicket::core
