// ThreadPoolExecutor: a plain std::thread pool implementing SystemExecutor, standing in for
// the fiber job system in the scheduler tests (real parallelism, nondeterministic timing).
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "halogen/ecs/executor.h"

namespace halogen::ecs::test {

class ThreadPoolExecutor final : public SystemExecutor {
 public:
  explicit ThreadPoolExecutor(unsigned threads) {
    for (unsigned i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~ThreadPoolExecutor() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  void submit(std::span<const Task> ready) override {
    {
      std::lock_guard lock(mutex_);
      queue_.insert(queue_.end(), ready.begin(), ready.end());
    }
    cv_.notify_all();
  }

  void wait(const std::atomic<std::uint32_t>& remaining) override {
    for (std::uint32_t v = remaining.load(std::memory_order_acquire); v != 0;
         v = remaining.load(std::memory_order_acquire)) {
      remaining.wait(v, std::memory_order_acquire);
    }
  }

 private:
  void work() {
    for (;;) {
      Task t;
      {
        std::unique_lock lock(mutex_);
        cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (stop_ && queue_.empty()) return;
        t = queue_.front();
        queue_.pop_front();
      }
      t();
    }
  }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Task> queue_;
  std::vector<std::thread> workers_;
  bool stop_ = false;
};

}  // namespace halogen::ecs::test
