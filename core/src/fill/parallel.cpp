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
  std::atomic<int> next{0};
  std::mutex mu;
  std::condition_variable cv;
  std::vector<int> finished;  // by the other threads, not yet reported
  finished.reserve(n);        // a worker never allocates
  int running = 0;            // other threads started and not yet done
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  // The first error (a piece's, the progress's, starting a thread) stops
  // the taking of pieces; every started thread is joined before it is
  // rethrown.
  auto fail = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mu);
    if (!error) error = e;
    failed = true;
  };
  auto work = [&](int slot) {
    for (int i = next++; i < n && !failed; i = next++) {
      try {
        task(i, slot);
      } catch (...) {
        fail(std::current_exception());
      }
      std::lock_guard<std::mutex> lock(mu);
      finished.push_back(i);
      cv.notify_one();
    }
    std::lock_guard<std::mutex> lock(mu);
    --running;
    cv.notify_one();
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int slot = 1; slot < threads && !failed; ++slot) {
    {
      std::lock_guard<std::mutex> lock(mu);
      ++running;
    }
    try {
      pool.emplace_back(work, slot);
    } catch (...) {  // no thread to be had: the others (and this one) do the rest
      std::lock_guard<std::mutex> lock(mu);
      --running;
      break;
    }
  }
  // The calling thread reports what the others finished between its own
  // pieces and, once none is left to take, while it waits for them.
  auto report = [&](std::unique_lock<std::mutex>& lock) {
    std::vector<int> now;
    now.swap(finished);
    lock.unlock();
    try {
      if (!failed)
        for (int i : now) done(i);
    } catch (...) {
      fail(std::current_exception());
    }
    lock.lock();
  };
  for (int i = next++; i < n && !failed; i = next++) {
    try {
      task(i, 0);
      if (!failed) done(i);
    } catch (...) {
      fail(std::current_exception());
    }
    std::unique_lock<std::mutex> lock(mu);
    report(lock);
  }
  {
    std::unique_lock<std::mutex> lock(mu);
    while (running > 0) {
      report(lock);
      cv.wait_for(lock, std::chrono::duration<double>(kHeartbeatSeconds / 2));
      lock.unlock();
      try {
        if (!failed) heartbeat();
      } catch (...) {
        fail(std::current_exception());
      }
      lock.lock();
    }
    report(lock);
  }
  for (std::thread& t : pool) t.join();
#if defined(__GLIBC__)
  // What the other threads freed stays in their own heaps (glibc's arenas),
  // where the rest of the fill cannot reuse it: on a 120 000-frame trial,
  // 170 MB more at the peak. Given back now.
  malloc_trim(0);
#endif
  if (error) std::rethrow_exception(error);
}
#endif

}  // namespace gapless
