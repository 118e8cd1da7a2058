// Independent pieces of one fill on several threads (internal to the fill).
//
// The native build runs them on up to FillOptions::threads threads; the wasm
// build, which has none, runs them in order on the calling thread. Each
// piece writes only its own outputs, so the result is the same bits for any
// number of threads and in both builds: only the order in which the pieces
// finish differs.
#pragma once

#include <functional>

namespace gapless {

// Runs task(i, slot) for every i in [0, n), on at most `threads` threads,
// the calling one included; `slot` (0 .. threads - 1) names the thread, for
// scratch memory of its own (slot 0 is the calling thread). The calling
// thread keeps its fill's heartbeat going (gapless/progress.h) while it waits
// for the others, and runs done(i) for every finished piece, in the order
// they finish (the progress of the fill: other threads report nothing).
// An exception thrown by a piece is rethrown here once every thread stopped.
// A template, so that the wasm build, which runs the pieces in a plain loop,
// carries no function wrappers (its size budget).
template <class Task, class Done>
void parallel_for(int n, int threads, const Task& task, const Done& done);

// parallel_for on threads (native builds).
void parallel_for_threads(int n, int threads, const std::function<void(int i, int slot)>& task,
                          const std::function<void(int i)>& done);

template <class Task, class Done>
void parallel_for(int n, int threads, const Task& task, const Done& done) {
#if GAPLESS_THREADS
  if (threads > 1 && n > 1) return parallel_for_threads(n, threads, task, done);
#else
  (void)threads;
#endif
  for (int i = 0; i < n; ++i) {
    task(i, 0);
    done(i);
  }
}

template <class Task>
void parallel_for(int n, int threads, const Task& task) {
  parallel_for(n, threads, task, [](int) {});
}

// The number of threads `parallel_for` would use for `wanted` (1 in builds
// without threads).
int usable_threads(int wanted);

}  // namespace gapless
