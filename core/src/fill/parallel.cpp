#include "parallel.h"

#include <algorithm>
#include <exception>

#include "gapless/progress.h"

#if GAPLESS_THREADS
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#endif

namespace gapless {

int usable_threads(int wanted) {
#if GAPLESS_THREADS
  return std::max(1, wanted);
#else
  (void)wanted;
  return 1;
#endif
}

#if GAPLESS_THREADS
void parallel_for_threads(int n, int threads, const std::function<void(int, int)>& task,
                          const std::function<void(int)>& done) {
  threads = std::min(usable_threads(threads), n);
  {
    std::atomic<int> next{0};
    std::mutex mu;
    std::condition_variable cv;
    std::vector<int> finished;  // by the other threads, not yet reported
    int running = threads - 1;
    std::exception_ptr error;
    std::atomic<bool> failed{false};
    auto work = [&](int slot) {
      for (int i = next++; i < n && !failed; i = next++) {
        try {
          task(i, slot);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mu);
          if (!error) error = std::current_exception();
          failed = true;
        }
        std::lock_guard<std::mutex> lock(mu);
        finished.push_back(i);
        cv.notify_one();
      }
    };
    std::vector<std::thread> pool;
    for (int slot = 1; slot < threads; ++slot)
      pool.emplace_back([&, slot] {
        work(slot);
        std::lock_guard<std::mutex> lock(mu);
        --running;
        cv.notify_one();
      });
    // The calling thread reports what the others finished between its own
    // pieces and, once none is left to take, while it waits for them.
    auto report = [&](std::unique_lock<std::mutex>& lock) {
      std::vector<int> now;
      now.swap(finished);
      lock.unlock();
      if (done && !failed)
        for (int i : now) done(i);
      lock.lock();
    };
    for (int i = next++; i < n && !failed; i = next++) {
      try {
        task(i, 0);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        failed = true;
      }
      if (done && !failed) done(i);
      std::unique_lock<std::mutex> lock(mu);
      report(lock);
    }
    {
      std::unique_lock<std::mutex> lock(mu);
      while (running > 0 || !finished.empty()) {
        report(lock);
        if (running == 0) break;
        cv.wait_for(lock, std::chrono::duration<double>(kHeartbeatSeconds / 2));
        lock.unlock();
        heartbeat();
        lock.lock();
      }
      report(lock);
    }
    for (std::thread& t : pool) t.join();
#if defined(__GLIBC__)
    // What the other threads freed stays in their own heaps (glibc's
    // arenas), where the rest of the fill cannot reuse it: on a 120 000-frame
    // trial, 170 MB more at the peak. Given back now.
    malloc_trim(0);
#endif
    if (error) std::rethrow_exception(error);
  }
}
#endif

}  // namespace gapless
