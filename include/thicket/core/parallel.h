// Items handed out in order to threads as each is free: the queue, and a loop on a pool of
// threads of its own (opencv_threads.h has one on OpenCV's threads).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace thicket::core {

// Items [0, n) handed out in order to the threads that call work(), each taking the next item
// when it is done with one. After the first exception no further item starts; rethrow()
// throws it once the threads are done.
class ItemQueue {
 public:
  explicit ItemQueue(std::size_t n) : n_(n) {}

  template <typename Body>
  void work(const Body& body) {
    while (!stop_) {
      const std::size_t i = next_++;
      if (i >= n_) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        stop_ = true;
      }
    }
  }

  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::size_t n_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::exception_ptr error_;
};

// Runs body(i) for i in [0, n) on min(workers, n) threads (workers < 1: one), each taking
// the next item when it is done with one. After the first exception no further item starts;
// the running ones finish and that exception is rethrown here.
template <typename Body>
void parallel_for(std::size_t n, int workers, const Body& body) {
  ItemQueue items(n);
  const auto work = [&] { items.work(body); };
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(std::max(workers, 1)),
                                                    std::max<std::size_t>(n, 1));
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  items.rethrow();
}

}  // namespace thicket::core
