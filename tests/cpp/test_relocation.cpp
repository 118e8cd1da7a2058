// A marker that sits elsewhere on its segment after a gap than before it
// (re-stuck, or its label moved to another marker), and a ghost sample
// between two gaps: the fill joins two places the marker cannot both have
// had, so it is warned about, and auto does not write it as good.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "fill_checks.h"
#include "gapless/fill.h"
#include "gapless/gaps.h"
#include "gapless/review.h"
#include "synthetic.h"

namespace gapless {
namespace {

using testing::punch;

// Two rigid segments (5 and 4 markers, 60-160 mm apart) that turn and
// travel independently, 0.2 mm noise; 100 Hz.
Trial two_segments(int frames, unsigned seed) {
  Trial t;
  t.rate = 100;
  t.units = "mm";
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.2);
  const double local[9][3] = {{0, 0, 0},    {120, 0, 0},  {0, 100, 0}, {60, 60, 80},
                              {100, 90, 30}, {0, 0, 0},   {0, 140, 0}, {70, 0, 60},
                              {40, 120, 90}};
  for (int m = 0; m < 9; ++m) t.markers.push_back((m < 5 ? "A" : "B") + std::to_string(m));
  t.xyz.resize(static_cast<size_t>(frames) * 9 * 3);
  for (int f = 0; f < frames; ++f) {
    t.frame_numbers.push_back(f + 1);
    t.times.push_back(f / t.rate);
    const double s = f / t.rate;
    for (int seg = 0; seg < 2; ++seg) {
      // rotation about z then x, angles and origin moving with the segment
      const double yaw = 0.8 * std::sin(2 * M_PI * (0.4 + 0.3 * seg) * s);
      const double roll = 0.5 * std::cos(2 * M_PI * (0.25 + 0.2 * seg) * s);
      const double origin[3] = {300 * seg + 200 * std::sin(2 * M_PI * 0.2 * s), 150 * s,
                                900 + 60 * std::sin(2 * M_PI * (0.9 + seg) * s)};
      const int from = seg == 0 ? 0 : 5, to = seg == 0 ? 5 : 9;
      for (int m = from; m < to; ++m) {
        const double* p = local[m];
        const double x1 = std::cos(yaw) * p[0] - std::sin(yaw) * p[1];
        const double y1 = std::sin(yaw) * p[0] + std::cos(yaw) * p[1];
        const double z1 = p[2];
        const double y2 = std::cos(roll) * y1 - std::sin(roll) * z1;
        const double z2 = std::sin(roll) * y1 + std::cos(roll) * z1;
        t.at(f, m, 0) = origin[0] + x1 + noise(rng);
        t.at(f, m, 1) = origin[1] + y2 + noise(rng);
        t.at(f, m, 2) = origin[2] + z2 + noise(rng);
      }
    }
  }
  return t;
}

// Moves marker m by `by` (mm, along the segment's own first axis A0 -> A1)
// from frame `from` on, as a marker stuck back elsewhere on its segment.
void restick(Trial& t, int m, int from, double by) {
  for (int f = from; f < static_cast<int>(t.num_frames()); ++f) {
    double u[3], n = 0;
    for (int a = 0; a < 3; ++a) u[a] = t.at(f, 1, a) - t.at(f, 0, a), n += u[a] * u[a];
    for (int a = 0; a < 3; ++a) t.at(f, m, a) += by * u[a] / std::sqrt(n);
  }
}

int with(const GapResult& r, const std::string& text) {
  int n = 0;
  for (const std::string& w : r.warnings) n += w.find(text) != std::string::npos;
  return n;
}

const GapResult& gap_at(const FillReport& report, int marker, int start) {
  for (const GapResult& r : report.gaps)
    if (r.gap.marker == marker && r.gap.start == start) return r;
  ADD_FAILURE() << "no gap at " << marker << ", " << start;
  return report.gaps.front();
}

TEST(Relocation, AMarkerStuckBackElsewhereIsWarnedAboutAndNotWrittenAsGood) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Trial t = two_segments(800, seed);
    restick(t, 3, 400, 40.0);
    punch(t, 3, 380, 419);
    const Trial unfilled = t;
    FillOptions o;  // auto
    Result<FillReport> r = fill(t, o, nullptr);
    ASSERT_TRUE(r) << r.error();
    const GapResult& g = gap_at(*r, 3, 380);
    ASSERT_EQ(with(g, "across the gap"), 1) << seed;
    EXPECT_EQ(with(g, "come off and been stuck back, or its label moved"), 1);
    // Held, or written with at least a quarter of the shift expected; never
    // good.
    EXPECT_TRUE(!g.filled || g.expected_mean >= 40.0 / 4 * 0.8) << seed << " " << g.expected_mean;
    // A single method fills it (the user asked for it) with the same warning.
    Trial single = unfilled;
    FillOptions linear;
    linear.method = Method::Linear;
    Result<FillReport> l = fill(single, linear, nullptr);
    ASSERT_TRUE(l);
    const GapResult& lg = gap_at(*l, 3, 380);
    EXPECT_TRUE(lg.filled);
    EXPECT_EQ(with(lg, "across the gap"), 1);
    EXPECT_GE(lg.expected_mean, 40.0 / 4 * 0.8);
  }
}

TEST(Relocation, GapsOfMarkersThatStayOnTheirSegmentAreNotWarnedAbout) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    Trial t = two_segments(800, seed);
    punch(t, 3, 380, 419);
    punch(t, 1, 100, 104);
    punch(t, 6, 500, 579);
    punch(t, 8, 650, 651);
    // a measured frame between two gaps, where it belongs
    punch(t, 2, 200, 219);
    punch(t, 2, 221, 240);
    FillOptions o;
    Result<FillReport> r = fill(t, o, nullptr);
    ASSERT_TRUE(r) << r.error();
    for (const GapResult& g : r->gaps) {
      EXPECT_EQ(with(g, "on its segment"), 0) << seed << " " << g.gap.marker;
      EXPECT_EQ(with(g, "across the gap"), 0) << seed << " " << g.gap.marker;
    }
  }
}

TEST(Relocation, AGhostBetweenTwoGapsIsWarnedAboutOnBoth) {
  Trial t = two_segments(800, 5);
  const Trial truth = t;
  punch(t, 2, 300, 320);
  punch(t, 2, 322, 345);
  t.at(321, 2, 0) += 60;  // one sample 60 mm off: a ghost, or another marker
  t.at(321, 2, 2) -= 30;
  FillOptions o;
  Result<FillReport> r = fill(t, o, nullptr);
  ASSERT_TRUE(r) << r.error();
  for (int start : {300, 322}) {
    const GapResult& g = gap_at(*r, 2, start);
    EXPECT_EQ(with(g, "measured frame 322 between two of its gaps"), 1) << start;
    EXPECT_EQ(with(g, "a ghost or a swapped label"), 1) << start;
    EXPECT_TRUE(!g.filled || g.expected_mean >= 10.0) << start << " " << g.expected_mean;
  }
  // The ghost itself is measured: it stays as it was, bit for bit.
  EXPECT_EQ(t.at(321, 2, 0), truth.at(321, 2, 0) + 60);
}

TEST(Relocation, AValueFrozenBeforeTheGapIsWarnedAbout) {
  // The exporter repeats the last value for 0.2 s, then leaves the rest
  // empty: the fill starts from where the marker was 0.2 s before.
  Trial t = two_segments(800, 7);
  for (int f = 360; f < 380; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, 3, a) = t.at(359, 3, a);
  punch(t, 3, 380, 419);
  Trial still = t;
  FillOptions o;
  Result<FillReport> r = fill(t, o, nullptr);
  ASSERT_TRUE(r) << r.error();
  const GapResult& g = gap_at(*r, 3, 380);
  EXPECT_EQ(with(g, "holds one exact position in frames 360-380, next to the gap"), 1);
  EXPECT_EQ(with(g, "a value the exporter kept while the marker was hidden"), 1);
  EXPECT_TRUE(!g.filled || g.expected_mean >= 5.0) << g.expected_mean;
  // A marker that is still (its neighbours too) is not flagged for it.
  Trial quiet = two_segments(800, 7);
  for (int f = 0; f < 800; ++f)
    for (int m = 0; m < 9; ++m)
      for (int a = 0; a < 3; ++a) quiet.at(f, m, a) = quiet.at(0, m, a) + 1e-3 * ((f * 7 + m * 3 + a) % 5);
  for (int f = 360; f < 380; ++f)
    for (int a = 0; a < 3; ++a) quiet.at(f, 3, a) = quiet.at(359, 3, a);
  punch(quiet, 3, 380, 419);
  Result<FillReport> q = fill(quiet, o, nullptr);
  ASSERT_TRUE(q) << q.error();
  EXPECT_EQ(with(gap_at(*q, 3, 380), "holds one exact position"), 0);
}

TEST(Relocation, AReviewedFillCarriesTheWarningOnce) {
  // The page's review writes a chosen or accepted fill and checks it again:
  // the warning it carries is not added a second time.
  Trial t = two_segments(800, 1);
  restick(t, 3, 400, 40.0);
  punch(t, 3, 380, 419);
  const Trial unfilled = t;
  FillOptions o;
  o.keep_alternatives = true;
  Result<FillReport> r = fill(t, o, nullptr);
  ASSERT_TRUE(r) << r.error();
  size_t index = 0;
  while (index < r->gaps.size() && r->gaps[index].gap.start != 380) ++index;
  ASSERT_LT(index, r->gaps.size());
  const GapResult& before = r->gaps[index];
  ASSERT_EQ(with(before, "across the gap"), 1);
  const Decision what = before.filled ? Decision::Choose : Decision::Accept;
  FillReport report = *r;
  Result<Trial> after = apply_decisions(unfilled, report, {{index, what, Method::Linear, ""}});
  ASSERT_TRUE(after) << after.error();
  const GapResult& g = report.gaps[index];
  EXPECT_TRUE(g.filled);
  EXPECT_EQ(with(g, "across the gap"), 1);
  EXPECT_GE(g.expected_mean, 5.0);
}

TEST(Relocation, HowFarItMovedIsNotTakenFromAFrameAcrossAJoint) {
  // A2 and A4 never measured: A3's judges are A1, A0 and a marker of the
  // other segment. The position in their frame turns with the joint; the
  // expectation rests on the distance change alone then (the review of this
  // stop: 150 mm "moved" for a 30 mm re-stick).
  for (int length : {20, 60}) {
    Trial t = two_segments(1200, 3);
    for (int f = 0; f < 1200; ++f)
      for (int a = 0; a < 3; ++a)
        t.at(f, 2, a) = t.at(f, 4, a) = std::numeric_limits<double>::quiet_NaN();
    restick(t, 3, 500 + length / 2, 30.0);
    punch(t, 3, 500, 500 + length - 1);
    FillChecks c = fill_checks(t, {3});
    find_relocations(t, find_gaps(t), static_cast<int>(t.num_frames()), &c);
    for (const Relocation& r : c.relocations)
      if (r.marker == 3) EXPECT_LE(r.moved, 30.0 + 2.0) << length;
  }
}

TEST(Relocation, AFrozenValueAtTheTrialsStartIsJudgedAloneOrWithOtherGaps) {
  // Whether the edge gap is flagged does not depend on an unrelated gap of
  // the same marker elsewhere (the review of this stop), and its
  // expectation is not raised: the fill joins one border only.
  std::vector<std::string> said[2];
  for (int other = 0; other < 2; ++other) {
    Trial t = two_segments(800, 7);
    for (int f = 30; f < 50; ++f)
      for (int a = 0; a < 3; ++a) t.at(f, 3, a) = t.at(29, 3, a);
    for (int f = 0; f < 30; ++f)
      for (int a = 0; a < 3; ++a) t.at(f, 3, a) = std::numeric_limits<double>::quiet_NaN();
    if (other) punch(t, 3, 600, 605);
    FillChecks c = fill_checks(t, {3});
    find_relocations(t, find_gaps(t), static_cast<int>(t.num_frames()), &c);
    const Relocation* r = relocation_of(c, Gap{3, 0, 29, true, false});
    ASSERT_NE(r, nullptr) << other;
    EXPECT_EQ(r->frozen_start, 30);
    EXPECT_EQ(r->frozen_end, 49);
    GapResult g;
    g.gap = Gap{3, 0, 29, true, false};
    g.filled = true;
    g.expected_mean = 1.0;
    Trial filled = t;
    for (int f = 0; f < 30; ++f)
      for (int a = 0; a < 3; ++a) filled.at(f, 3, a) = t.at(30, 3, a);
    std::vector<std::string> trial_warnings;
    check_filled_gap(filled, c, g, &trial_warnings);
    EXPECT_EQ(g.expected_mean, 1.0) << "an edge gap's expectation is not raised";
    for (const std::string& w : g.warnings)
      if (w.find("holds one exact position") != std::string::npos) said[other].push_back(w);
  }
  // (the judges may differ: the other gap leaves other frames to choose them by)
  for (int other = 0; other < 2; ++other) {
    ASSERT_EQ(said[other].size(), 1u) << other;
    EXPECT_EQ(said[other][0].rfind("A3 holds one exact position in frames 31-50, next to the gap", 0),
              0u);
  }
}

TEST(Relocation, IsJudgedOnTheTargetsFramesOnly) {
  Trial t = two_segments(600, 6);
  restick(t, 3, 300, 40.0);
  punch(t, 3, 280, 319);
  FillChecks c = fill_checks(t, {3});
  const std::vector<Gap> gaps = find_gaps(t);
  find_relocations(t, gaps, static_cast<int>(t.num_frames()), &c);
  ASSERT_EQ(c.relocations.size(), 1u);
  // A distance changes by at most the move; the position in the
  // neighbours' frame by the move itself.
  EXPECT_GT(c.relocations[0].shift, kRelocationMinMm);
  EXPECT_LE(c.relocations[0].shift, 40.0 + 1.0);
  EXPECT_NEAR(c.relocations[0].moved, 40.0, 2.0);
  // The same gap in a target of 310 frames (a training trial joined after):
  // its after side is not the target's, so there is nothing to judge.
  FillChecks short_target = fill_checks(t, {3});
  find_relocations(t, gaps, 310, &short_target);
  EXPECT_TRUE(short_target.relocations.empty());
}

}  // namespace
}  // namespace gapless
