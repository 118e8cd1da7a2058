// A fill on several threads (FillOptions::threads, parallel.h): the same bits
// and the same report as on one, on every path the validation takes.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "gapless/fill.h"
#include "gapless/report.h"
#include "parallel.h"
#include "synthetic.h"

namespace gapless {
namespace {

using testing::punch;
using testing::synthetic_trial;

// Gaps in six markers: interior ones of several lengths, one at the start,
// one at the end, two markers missing together.
Trial gapped_trial(int frames) {
  Trial t = synthetic_trial(frames, 14, 7);
  punch(t, 1, 100, 180);
  punch(t, 1, frames / 2, frames / 2 + 30);
  punch(t, 3, 0, 60);
  punch(t, 5, frames - 90, frames - 1);
  punch(t, 7, 300, 340);
  punch(t, 8, 310, 360);
  punch(t, 10, 50, 57);
  return t;
}

struct Outcome {
  Trial filled;
  std::string report;
  int last_done = -1, last_total = -1;
  bool monotone = true;
};

Outcome fill_with(int threads, FillOptions o, int frames = 1500) {
  Outcome out;
  out.filled = gapped_trial(frames);
  o.threads = threads;
  int before = 0;
  Result<FillReport> r = fill(out.filled, o, [&](int done, int total, const std::string&) {
    // Steps of one scale: never backwards.
    const long long at = static_cast<long long>(done) * 1000000 / (total > 0 ? total : 1);
    out.monotone = out.monotone && at >= before;
    before = static_cast<int>(at);
    out.last_done = done, out.last_total = total;
  });
  EXPECT_TRUE(r.ok());
  if (r.ok()) out.report = report_json(out.filled, *r, o, ReportContext{"t.trc", "o.trc"});
  return out;
}

void expect_same(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.filled.xyz.size(), b.filled.xyz.size());
  EXPECT_EQ(0, std::memcmp(a.filled.xyz.data(), b.filled.xyz.data(),
                           a.filled.xyz.size() * sizeof(double)));
  EXPECT_EQ(a.report, b.report);
}

TEST(Threads, AutoFillsTheSameBitsOnAnyNumberOfThreads) {
  FillOptions o;
  const Outcome one = fill_with(1, o);
  // The fill did something: most gaps filled, so equal bits are no accident
  // of an empty result.
  EXPECT_NE(one.report.find("\"status\":\"filled\""), std::string::npos);
  for (int threads : {2, 3, 8}) {
    SCOPED_TRACE(threads);
    const Outcome many = fill_with(threads, o);
    expect_same(one, many);
    EXPECT_TRUE(many.monotone);
    EXPECT_EQ(many.last_done, many.last_total);
  }
}

TEST(Threads, ALongTrialsThinnedValidationIsTheSameOnAnyNumberOfThreads) {
  FillOptions o;
  o.validation_frames = 500;  // the 1500-frame trial is "long": thinned copies
  const Outcome one = fill_with(1, o);
  const Outcome many = fill_with(3, o);
  expect_same(one, many);
  // And thinning changed the estimates, so this path differs from the whole one.
  EXPECT_NE(one.report, fill_with(1, FillOptions{}).report);
}

TEST(Threads, WithoutRoomForACopyPerThreadTheWholeTrialPassComesAfter) {
  for (int validation_frames : {10000, 500}) {
    SCOPED_TRACE(validation_frames);
    FillOptions o;
    o.validation_frames = validation_frames;
    o.thread_copy_bytes = 0;  // one shared working copy, after the parallel part
    const Outcome one = fill_with(1, o);
    const Outcome many = fill_with(4, o);
    expect_same(one, many);
    EXPECT_TRUE(many.monotone);
    EXPECT_EQ(many.last_done, many.last_total);
  }
}

TEST(Threads, SingleMethodsWithValidationAreTheSame) {
  for (Method m : {Method::Pca, Method::Local, Method::Blend, Method::Spline}) {
    SCOPED_TRACE(method_name(m));
    FillOptions o;
    o.method = m;
    expect_same(fill_with(1, o), fill_with(3, o));
  }
}

TEST(ParallelFor, RunsEveryPieceOnceAndReportsEachOnTheCallingThread) {
  const int n = 50;
  std::vector<std::atomic<int>> runs(n);
  std::vector<int> reported(n, 0);
  std::atomic<int> max_slot{0};
  const std::thread::id caller = std::this_thread::get_id();
  bool reports_on_caller = true;
  parallel_for(
      n, 4,
      [&](int i, int slot) {
        ++runs[i];
        int seen = max_slot;
        while (slot > seen && !max_slot.compare_exchange_weak(seen, slot)) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      },
      [&](int i) {
        ++reported[i];
        reports_on_caller = reports_on_caller && std::this_thread::get_id() == caller;
      });
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(runs[i], 1) << i;
    EXPECT_EQ(reported[i], 1) << i;
  }
  EXPECT_TRUE(reports_on_caller);
  EXPECT_LT(max_slot, 4);
}

TEST(ParallelFor, AnExceptionInAPieceReachesTheCaller) {
  EXPECT_THROW(parallel_for(20, 3,
                            [](int i, int) {
                              if (i == 7) throw std::runtime_error("piece 7");
                            }),
               std::runtime_error);
}

TEST(ParallelFor, AnExceptionInTheProgressReachesTheCallerAfterEveryThreadStopped) {
  std::atomic<int> running{0};
  EXPECT_THROW(parallel_for(
                   40, 4,
                   [&](int, int) {
                     ++running;
                     std::this_thread::sleep_for(std::chrono::milliseconds(2));
                     --running;
                   },
                   [&](int i) {
                     if (i >= 0) throw std::runtime_error("progress");
                   }),
               std::runtime_error);
  EXPECT_EQ(running, 0);  // every piece that started has ended
}

}  // namespace
}  // namespace gapless
