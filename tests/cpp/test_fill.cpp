// Unit tests of gaps and every fill method on generated trials.
#include <cmath>
#include <gtest/gtest.h>

#include <cstring>

#include "gapless/fill.h"
#include "gapless/gaps.h"
#include "fill/interpolate.h"
#include "synthetic.h"

namespace gapless {
namespace {

using testing::max_error;
using testing::punch;
using testing::synthetic_trial;

// Every sample measured in `before` is bit-identical in `after`.
void expect_measured_unchanged(const Trial& before, const Trial& after) {
  ASSERT_EQ(before.xyz.size(), after.xyz.size());
  for (size_t i = 0; i < before.xyz.size(); ++i)
    if (!std::isnan(before.xyz[i]))
      ASSERT_EQ(std::memcmp(&before.xyz[i], &after.xyz[i], sizeof(double)), 0) << "sample " << i;
}

TEST(Gaps, RunsWithEdgesAndLengths) {
  Trial t = synthetic_trial(20, 3);
  punch(t, 0, 0, 2);             // at start
  punch(t, 0, 10, 10);           // single frame
  punch(t, 2, 15, 19);           // at end
  t.at(5, 1, 2) = std::nan("");  // one coordinate: the marker counts as missing
  const std::vector<Gap> gaps = find_gaps(t);
  ASSERT_EQ(gaps.size(), 4u);
  EXPECT_EQ(gaps[0].marker, 0);
  EXPECT_EQ(gaps[0].start, 0);
  EXPECT_EQ(gaps[0].end, 2);
  EXPECT_TRUE(gaps[0].at_start);
  EXPECT_FALSE(gaps[0].at_end);
  EXPECT_EQ(gaps[1].length(), 1);
  EXPECT_EQ(gaps[2].marker, 1);
  EXPECT_EQ(gaps[2].start, 5);
  EXPECT_EQ(gaps[3].end, 19);
  EXPECT_TRUE(gaps[3].at_end);
  EXPECT_NEAR(missing_fraction(t), (3 + 1 + 1 + 5) / 60.0, 1e-12);
}

TEST(Linear, ExactOnLinearMotionAndLeavesMeasuredSamples) {
  Trial t = synthetic_trial(50, 2);
  for (int f = 0; f < 50; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, 0, a) = 10 + 3.5 * f * (a + 1);
  const Trial truth = t;
  punch(t, 0, 10, 30);
  const Trial gapped = t;
  FillOptions o;
  o.method = Method::Linear;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->gaps.size(), 1u);
  EXPECT_TRUE(r->gaps[0].filled);
  EXPECT_LT(max_error(t, truth, 0, 10, 30), 1e-9);
  expect_measured_unchanged(gapped, t);
}

// Border blending removes a model fill's offset at its borders. On a marker
// accelerating steadily (a parabola, 50 Hz-like steps) a fill that is the
// truth shifted by a constant comes back as the truth: the step out of the
// gap is the mean of the fill's last step and the measured one beyond, exact
// for a constant acceleration. (Stepping along the fill's own slope alone
// left half the acceleration per frame as an offset, spread over the gap: a
// quarter of a millimetre per mm/frame^2 here, 20 mm for a foot at 50 Hz.)
TEST(BlendBorders, AConstantOffsetOnAnAcceleratingMarkerIsRemovedExactly) {
  Trial truth = synthetic_trial(60, 2);
  const double acc[3] = {4.0, -2.5, 1.0};  // mm per frame^2
  for (int f = 0; f < 60; ++f)
    for (int a = 0; a < 3; ++a) truth.at(f, 0, a) = 100 + 7 * f + 0.5 * acc[a] * f * f;
  Trial measured = truth;
  punch(measured, 0, 20, 39);
  const Gap gap = find_gaps(measured)[0];
  Trial fill = measured;
  for (int f = 20; f <= 39; ++f)
    for (int a = 0; a < 3; ++a) fill.at(f, 0, a) = truth.at(f, 0, a) + 12.0 + a;  // a model's bias
  blend_borders(measured, fill, gap);
  EXPECT_LT(max_error(fill, truth, 0, 20, 39), 1e-9);
  // At the trial's end (one border) the bias decays from the border: gone at it.
  Trial end = truth;
  punch(end, 0, 45, 59);
  const Gap end_gap = find_gaps(end)[0];
  Trial end_fill = end;
  for (int f = 45; f <= 59; ++f)
    for (int a = 0; a < 3; ++a) end_fill.at(f, 0, a) = truth.at(f, 0, a) + 5.0;
  blend_borders(end, end_fill, end_gap);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(end_fill.at(45, 0, a), truth.at(45, 0, a), 1e-9);
}

// At a low rate in a fast motion the step out of the gap misses by more than
// a good model's offset: a marker swinging with a period of 8 frames (a
// runner's foot at 25 Hz moves like that) has third differences of some
// 45 mm, and the step-out misses by half of that. The blend measures that
// miss on the measured frames beside each border and shrinks an offset
// within twice of it: a fill 0.3 mm off stays within a millimetre (a full
// blend put it some 20 mm off), while a fill 200 mm off still loses most of
// its offset.
TEST(BlendBorders, AnOffsetWithinTheStepOutsMissIsNotAppliedOneFarBeyondItIs) {
  Trial truth = synthetic_trial(60, 2);
  constexpr double kPi = 3.14159265358979323846;
  for (int f = 0; f < 60; ++f)
    for (int a = 0; a < 3; ++a) truth.at(f, 0, a) = 500 + 100 * std::sin(2 * kPi * f / 8 + a);
  Trial measured = truth;
  punch(measured, 0, 20, 24);
  const Gap gap = find_gaps(measured)[0];
  auto blended = [&](double bias) {
    Trial fill = measured;
    for (int f = 20; f <= 24; ++f)
      for (int a = 0; a < 3; ++a) fill.at(f, 0, a) = truth.at(f, 0, a) + bias;
    blend_borders(measured, fill, gap);
    return max_error(fill, truth, 0, 20, 24);
  };
  EXPECT_LT(blended(0.3), 1.0);
  const double far = blended(200.0);
  EXPECT_LT(far, 0.25 * 200.0 * std::sqrt(3.0));
}

// What the blend reads beyond a border must be a measurement of this trial:
// not a neighbouring gap's fill from the same pass (a pass fills every gap
// into the trial it reads), not the first frame of a training trial joined
// after it (--train). Either way the result must not depend on that frame.
TEST(BlendBorders, ReadsNoFillOfAnotherGapAndNoFrameOfAnotherTrial) {
  Trial truth = synthetic_trial(60, 2);
  for (int f = 0; f < 60; ++f)
    for (int a = 0; a < 3; ++a) truth.at(f, 0, a) = 100 + 7 * f + 1.5 * f * f;
  // Two gaps of marker 0, one measured frame (21) between them; both filled.
  Trial measured = truth;
  punch(measured, 0, 10, 20);
  punch(measured, 0, 22, 30);
  const std::vector<Gap> gaps = find_gaps(measured);
  ASSERT_EQ(gaps.size(), 2u);
  auto filled_with = [&](double error_at_20) {
    Trial t = measured;
    for (int f : {10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 22, 23, 24, 25, 26, 27, 28, 29, 30})
      for (int a = 0; a < 3; ++a) t.at(f, 0, a) = truth.at(f, 0, a) + 3.0;
    for (int a = 0; a < 3; ++a) t.at(20, 0, a) += error_at_20;
    blend_borders(t, t, gaps[1], blend_bounds(gaps, 1, {}));
    return t;
  };
  const Trial a = filled_with(0), b = filled_with(50);
  for (int f = 22; f <= 30; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.at(f, 0, k), b.at(f, 0, k)) << f;
  // Two trials joined at frame 40 (a training trial after the target): a gap
  // ending at 38 has its measured neighbour at 39, the target's last frame;
  // frame 40 belongs to the other trial, wherever it lies.
  Trial joined = truth;
  punch(joined, 0, 30, 38);
  const std::vector<Gap> jg = find_gaps(joined);
  ASSERT_EQ(jg.size(), 1u);
  auto blended = [&](double frame40_x) {
    Trial src = joined;
    src.at(40, 0, 0) = frame40_x;
    Trial t = src;
    for (int f = 30; f <= 38; ++f)
      for (int k = 0; k < 3; ++k) t.at(f, 0, k) = truth.at(f, 0, k) + 3.0;
    blend_borders(src, t, jg[0], blend_bounds(jg, 0, {0, 40}));
    return t;
  };
  const Trial c = blended(truth.at(40, 0, 0)), d = blended(2000.0);
  for (int f = 30; f <= 38; ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c.at(f, 0, k), d.at(f, 0, k)) << f;
}

TEST(Spline, ReproducesACubicExactly) {
  Trial t = synthetic_trial(80, 2);
  for (int f = 0; f < 80; ++f)
    for (int a = 0; a < 3; ++a) {
      const double x = f / 10.0;
      t.at(f, 1, a) = 1 + (a + 1) * x - 0.7 * x * x + 0.05 * (a + 2) * x * x * x;
    }
  const Trial truth = t;
  punch(t, 1, 30, 44);
  t.at(20, 1, 0) = std::nan("");  // another gap among the knots
  FillOptions o;
  o.method = Method::Spline;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->filled_count(), 2);
  EXPECT_LT(max_error(t, truth, 1, 30, 44), 1e-7);
}

TEST(Interpolation, EdgeGapsStayGapsWithReason) {
  for (Method m : {Method::Linear, Method::Spline}) {
    Trial t = synthetic_trial(40, 2);
    punch(t, 0, 0, 4);
    punch(t, 1, 35, 39);
    FillOptions o;
    o.method = m;
    Result<FillReport> r = fill(t, o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->gaps.size(), 2u);
    for (const GapResult& g : r->gaps) {
      EXPECT_FALSE(g.filled);
      EXPECT_EQ(g.reason, "needs data on both sides");
    }
    EXPECT_TRUE(t.missing(0, 0) && t.missing(4, 0) && t.missing(39, 1));
  }
}

TEST(Pca, R2ReconstructsALongEndGapFromCoordination) {
  Trial t = synthetic_trial(600, 12, 3);
  const Trial truth = t;
  punch(t, 4, 300, 599);  // falls off for the last half: no interpolation possible
  const Trial gapped = t;
  Result<FillReport> r = fill(t, FillOptions{});
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r->gaps.size(), 1u);
  EXPECT_TRUE(r->gaps[0].filled) << r->gaps[0].reason;
  EXPECT_EQ(r->gaps[0].method, Method::Pca);
  EXPECT_LT(max_error(t, truth, 4, 300, 599), 1.0);  // motion amplitude ~100 mm
  expect_measured_unchanged(gapped, t);
}

TEST(Pca, R1AndR2FillSeveralMarkers) {
  for (Strategy s : {Strategy::R1, Strategy::R2}) {
    Trial t = synthetic_trial(800, 14, 5);
    const Trial truth = t;
    punch(t, 1, 100, 180);
    punch(t, 6, 150, 400);  // overlaps marker 1's gap
    punch(t, 9, 700, 799);
    const Trial gapped = t;
    FillOptions o;
    o.strategy = s;
    Result<FillReport> r = fill(t, o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->gaps.size(), 3u);
    for (const GapResult& g : r->gaps) EXPECT_TRUE(g.filled) << g.reason;
    EXPECT_LT(max_error(t, truth, 1, 100, 180), 2.0);
    EXPECT_LT(max_error(t, truth, 6, 150, 400), 2.0);
    EXPECT_LT(max_error(t, truth, 9, 700, 799), 2.0);
    expect_measured_unchanged(gapped, t);
  }
}

TEST(Pca, SignInvariantBasisDoesNotDependOnSignConvention) {
  Trial base = synthetic_trial(500, 10, 7, 0.5);
  punch(base, 3, 250, 499);
  FillOptions a, b;
  a.basis = b.basis = Basis::SignInvariant;
  a.signs = Signs::MaxAbsPositive;
  b.signs = Signs::Aligned;
  Trial ta = base, tb = base;
  ASSERT_TRUE(fill(ta, a).ok());
  ASSERT_TRUE(fill(tb, b).ok());
  EXPECT_LT(max_error(ta, tb, 3, 250, 499), 1e-9);
}

TEST(Pca, SigmaFollowsTheFileUnits) {
  Trial mm = synthetic_trial(400, 10, 11, 0.5);
  punch(mm, 2, 200, 399);
  Trial m = mm;
  m.units = "m";
  for (double& v : m.xyz) v /= 1000.0;
  ASSERT_TRUE(fill(mm, FillOptions{}).ok());
  ASSERT_TRUE(fill(m, FillOptions{}).ok());
  for (int f = 200; f < 400; ++f)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.at(f, 2, a) * 1000.0, mm.at(f, 2, a), 1e-6);
}

TEST(Pca2013, UsesNamedNeighboursAndRejectsUnknownOnes) {
  Trial t = synthetic_trial(500, 10, 13);
  const Trial truth = t;
  punch(t, 0, 250, 499);
  FillOptions o;
  o.method = Method::Pca2013;
  o.near = {"M2", "M3"};
  o.second = {"M4"};
  Trial capped = t;
  Result<FillReport> r = fill(capped, o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(r->gaps[0].filled);
  // 40 capped at the data's rank: 30 coordinates less the 3 zeroed and the 3
  // that the per-frame centring on the complete markers removes. PCs past it
  // are rounding-level directions (see pca_fill.cpp's rank-revealing cut).
  EXPECT_EQ(r->pcs_used, 24);
  // This trial has 3 latent motions: a handful of PCs carries them.
  o.num_pcs = 6;
  Trial filled = t;
  r = fill(filled, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->pcs_used, 6);
  EXPECT_LT(max_error(filled, truth, 0, 250, 499), 2.0);
  o.near = {"NOPE"};
  Result<FillReport> bad = fill(t, o);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("NOPE"), std::string::npos);
}

TEST(Degenerate, MarkerNeverMeasuredStaysAGap) {
  Trial t = synthetic_trial(300, 8);
  punch(t, 5, 0, 299);
  punch(t, 2, 100, 120);
  for (Strategy s : {Strategy::R1, Strategy::R2}) {
    Trial c = t;
    FillOptions o;
    o.strategy = s;
    Result<FillReport> r = fill(c, o);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->gaps.size(), 2u);
    EXPECT_TRUE(r->gaps[0].filled) << r->gaps[0].reason;
    EXPECT_FALSE(r->gaps[1].filled);
    EXPECT_EQ(r->gaps[1].reason, "marker never measured in this trial");
    for (int f = 0; f < 300; ++f) EXPECT_TRUE(c.missing(f, 5));
  }
  // auto says it once, not once per candidate.
  FillOptions automatic;
  automatic.method = Method::Auto;
  Result<FillReport> r = fill(t, automatic);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->gaps[0].filled) << r->gaps[0].reason;
  EXPECT_EQ(r->gaps[1].reason, "marker never measured in this trial");
}

TEST(Degenerate, TooFewCompleteFramesIsReportedNotGuessed) {
  Trial t = synthetic_trial(40, 10);
  punch(t, 0, 8, 39);  // 8 complete frames: too little motion to learn from
  Result<FillReport> r = fill(t, FillOptions{});
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  EXPECT_FALSE(r->gaps[0].filled);
  EXPECT_NE(r->gaps[0].reason.find("only 8 complete frames"), std::string::npos)
      << r->gaps[0].reason;
  for (int f = 8; f < 40; ++f) EXPECT_TRUE(t.missing(f, 0));
}

TEST(Pca, FewerCompleteFramesThanCoordinatesStillReconstruct) {
  // 40 markers = 120 coordinates, 60 complete frames: the covariance has rank
  // 59, which the coordination of a few latent motions fits easily.
  Trial t = synthetic_trial(120, 40, 5);
  const Trial truth = t;
  punch(t, 3, 60, 119);
  FillOptions pca;
  pca.method = Method::Pca;
  Result<FillReport> r = fill(t, pca);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  EXPECT_TRUE(r->gaps[0].filled) << r->gaps[0].reason;
  EXPECT_LT(max_error(t, truth, 3, 60, 119), 5.0);
}

TEST(Degenerate, ConstantColumnsAndEveryMarkerGappedStillGiveFiniteFills) {
  Trial t = synthetic_trial(600, 10, 17);
  for (int f = 0; f < 600; ++f) t.at(f, 7, 2) = 42.0;  // zero variance column
  const Trial truth = t;
  for (int m = 0; m < 10; ++m) punch(t, m, 20 + 50 * m, 30 + 50 * m);  // no complete marker
  FillOptions pca;
  pca.method = Method::Pca;
  Result<FillReport> r = fill(t, pca);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->warnings.empty());  // no per-frame centring possible
  for (const GapResult& g : r->gaps) EXPECT_TRUE(g.filled) << g.reason;
  for (double v : t.xyz) EXPECT_TRUE(std::isfinite(v));
  EXPECT_LT(max_error(t, truth, 3, 170, 180), 2.0);
  for (int f = 370; f <= 380; ++f)
    for (int a = 0; a < 2; ++a) EXPECT_NEAR(t.at(f, 7, a), truth.at(f, 7, a), 2.0);
}

TEST(Degenerate, R1WithoutAnyCompleteFrameSaysWhy) {
  Trial t = synthetic_trial(200, 6);
  punch(t, 0, 0, 99);
  punch(t, 1, 100, 199);
  FillOptions o;
  o.method = Method::Pca;
  o.strategy = Strategy::R1;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  for (const GapResult& g : r->gaps) {
    EXPECT_FALSE(g.filled);
    EXPECT_NE(g.reason.find("0 complete frames"), std::string::npos) << g.reason;
  }
}

TEST(Options, BadParametersAreErrors) {
  Trial t = synthetic_trial(50, 4);
  FillOptions o;
  o.sigma_mm = 0;
  EXPECT_FALSE(fill(t, o).ok());
  o = FillOptions{};
  o.min_cum_sv = 1.5;
  EXPECT_FALSE(fill(t, o).ok());
}

TEST(Methods, NamesRoundTrip) {
  for (Method m : {Method::Pca, Method::Pca2013, Method::Linear, Method::Spline}) {
    Method parsed;
    ASSERT_TRUE(parse_method(method_name(m), &parsed));
    EXPECT_EQ(parsed, m);
  }
  Method x;
  EXPECT_FALSE(parse_method("cubic", &x));
}

}  // namespace
}  // namespace gapless

namespace gapless {
namespace {

TEST(FillReport, AFillWithNoEstimateSaysSo) {
  // M1 measured in single frames only: no simulated gap fits, so pca (asked
  // for) fills with no expected error, and says why in a warning, not with
  // a bare null that reads like nothing to worry about.
  Trial t = testing::synthetic_trial(400, 8, 3);
  for (int f = 0; f < 400; ++f)
    if (f % 40 != 20)
      for (int a = 0; a < 3; ++a) t.at(f, 0, a) = std::numeric_limits<double>::quiet_NaN();
  FillOptions o;
  o.method = Method::Pca;
  Result<FillReport> r = fill(t, o, nullptr);
  ASSERT_TRUE(r) << r.error();
  int filled = 0;
  for (const GapResult& g : r->gaps) {
    if (!g.filled) continue;
    ++filled;
    EXPECT_TRUE(std::isnan(g.expected_mean));
    bool said = false;
    for (const std::string& w : g.warnings) said = said || w.rfind("no expected error: ", 0) == 0;
    EXPECT_TRUE(said) << g.gap.start;
  }
  EXPECT_GT(filled, 0);
}

}  // namespace
}  // namespace gapless
