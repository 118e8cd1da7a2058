// Trust in auto: one candidate set with estimates, estimates that hold at the
// real length and in the real gap's situation, a ceiling, and warnings.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include "auto.h"
#include "fill_checks.h"
#include "gapless/evaluate.h"
#include "gapless/fill.h"
#include "gapless/io.h"
#include "gapless/report.h"
#include "synthetic.h"
#include "test_data.h"
#include "validate.h"

namespace gapless {
namespace {

using testing::max_error;
using testing::mean_error;
using testing::punch;
using testing::synthetic_trial;

const MethodScore* score(const GapResult& g, Method m) {
  for (const MethodScore& s : g.expected)
    if (s.method == m) return &s;
  return nullptr;
}

// Fills `t` with method `m` alone, its other options the defaults (a single
// method self-validates).
Result<FillReport> fill_alone(Trial& t, Method m) {
  FillOptions o;
  o.method = m;
  return fill(t, o);
}

// Scales every marker's motion about its mean by `share` (a quiet trial);
// returns the markers' mean x and y, the axis for turn_about.
std::pair<double, double> quieten(Trial& t, double share) {
  const int frames = static_cast<int>(t.num_frames()), markers = static_cast<int>(t.num_markers());
  double cx = 0, cy = 0;
  for (int m = 0; m < markers; ++m)
    for (int a = 0; a < 3; ++a) {
      double mean = 0;
      for (int f = 0; f < frames; ++f) mean += t.at(f, m, a) / frames;
      for (int f = 0; f < frames; ++f) t.at(f, m, a) = mean + share * (t.at(f, m, a) - mean);
      if (a == 0) cx += mean / markers;
      if (a == 1) cy += mean / markers;
    }
  return {cx, cy};
}

// Turns every marker of frame f by `turn` radians about the vertical axis
// through (cx, cy).
void turn_about(Trial& t, int f, double cx, double cy, double turn) {
  const double c = std::cos(turn), sn = std::sin(turn);
  for (int m = 0; m < static_cast<int>(t.num_markers()); ++m) {
    const double x = t.at(f, m, 0) - cx, y = t.at(f, m, 1) - cy;
    t.at(f, m, 0) = cx + c * x - sn * y;
    t.at(f, m, 1) = cy + sn * x + c * y;
  }
}

// A quiet trial in which every marker moves with one big movement (a step,
// 300 mm over 1.5 s) that happens once, from frame 400 to 550.
Trial one_step_trial() {
  Trial t = synthetic_trial(1000, 12, 3, 0.05);
  for (int f = 0; f < 1000; ++f) {
    const double u = std::clamp((f - 400) / 150.0, 0.0, 1.0);
    const double step = 300 * (u - std::sin(2 * M_PI * u) / (2 * M_PI));  // smooth 0 -> 300
    const double lift = 80 * std::sin(M_PI * u);
    for (int m = 0; m < 12; ++m) {  // the whole body steps forward and up
      t.at(f, m, 0) += step;
      t.at(f, m, 2) += lift;
    }
  }
  return t;
}

TEST(AutoTrust, AGapOverTheOnlyMovementIsNotFilledByInterpolation) {
  // Validation elsewhere sees only quiet frames, where linear is nearly
  // exact; over the step it is off by ~100 mm. The other candidates' fills
  // disagree with it, which raises its expectation above theirs.
  Trial t = one_step_trial();
  const Trial truth = t;
  punch(t, 4, 400, 549);
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  const GapResult& g = r->gaps[0];
  ASSERT_TRUE(g.filled) << g.reason;
  EXPECT_NE(g.method, Method::Linear);
  EXPECT_NE(g.method, Method::Spline);
  const double actual = mean_error(t, truth, 4, 400, 549);
  Trial lin = truth;
  punch(lin, 4, 400, 549);
  FillOptions lo;
  lo.method = Method::Linear;
  ASSERT_TRUE(fill(lin, lo).ok());
  const double linear = mean_error(lin, truth, 4, 400, 549);
  EXPECT_GT(linear, 30.0);
  EXPECT_LT(actual, 0.25 * linear) << method_name(g.method);
  // Linear's row in the table says what the real gap shows, not the quiet frames.
  const MethodScore* ls = score(g, Method::Linear);
  ASSERT_NE(ls, nullptr);
  EXPECT_GT(ls->mean_error, 0.3 * linear);
  // The chosen fill's expectation is within a factor 3 of what it really is (or small).
  EXPECT_TRUE(std::isfinite(g.expected_mean));
  EXPECT_LT(actual, std::max(3 * g.expected_mean, 2.0));
}

TEST(AutoTrust, PcaAsAutoIsAutosPcaCandidateBitForBitBordersBlended) {
  // Marker 4 has a slow motion of its own, which no other marker shares: the
  // PCA cannot reconstruct it, so its fill meets the measured samples with an
  // offset at each border, and border blending moves it. auto's pca
  // candidate (kept with keep_alternatives) is what `--method pca
  // --pca-as-auto` writes, and differs from the same pca unblended.
  Trial t = synthetic_trial(600, 12, 3);
  for (int f = 0; f < 600; ++f) t.at(f, 4, 0) += 12.0 * std::sin(2 * M_PI * f / 450.0);
  punch(t, 4, 200, 279);
  punch(t, 4, 400, 439);
  const Trial gapped = t;
  FillOptions o;
  o.method = Method::Auto;
  o.keep_alternatives = true;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  FillOptions so;
  so.method = Method::Pca;
  so.pca_as_auto = true;
  Trial single = gapped, unblended = gapped;
  ASSERT_TRUE(fill(single, so).ok());
  so.blend = false;
  ASSERT_TRUE(fill(unblended, so).ok());
  int compared = 0;
  double moved = 0;
  for (const GapResult& g : r->gaps)
    for (const Alternative& a : g.alternatives) {
      if (a.method != Method::Pca) continue;
      ++compared;
      for (int f = g.gap.start; f <= g.gap.end; ++f)
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(single.at(f, 4, k), a.xyz[(f - g.gap.start) * 3 + k]) << "frame " << f;
          moved = std::max(moved, std::fabs(unblended.at(f, 4, k) - single.at(f, 4, k)));
        }
    }
  EXPECT_EQ(compared, 2);
  EXPECT_GT(moved, 1.0) << "the borders were blended (mm)";
}

TEST(AutoTrust, InterpolationAloneIsJudgedInItsGapsOwnFramesToo) {
  // The user asked for linear over the only step: it fills, and its
  // expectation comes from the neighbours interpolated over the same frames
  // (as auto judges it), not from the quiet frames its simulated gaps see.
  Trial t = one_step_trial();
  const Trial truth = t;
  punch(t, 4, 400, 549);
  for (Method m : {Method::Linear, Method::Spline}) {
    Trial single = t;
    const Result<FillReport> r = fill_alone(single, m);
    ASSERT_TRUE(r.ok());
    const GapResult& g = r->gaps[0];
    ASSERT_TRUE(g.filled) << g.reason;
    const double actual = mean_error(single, truth, 4, 400, 549);
    EXPECT_GT(actual, 30.0) << method_name(m);
    EXPECT_GT(g.expected_mean, actual / 3) << method_name(m);
    bool said = false;
    for (const std::string& w : g.warnings) said |= w.find("interpolated over the same") != std::string::npos;
    // (spline's own simulated gaps already expect more than the neighbours)
    if (m == Method::Linear) EXPECT_TRUE(said);
  }
}

// A smooth trial with a few sharp bursts (a foot strike, a tap): every
// marker shakes by 30 mm at 12 Hz for 0.3 s at frames 150, 450 and 750.
Trial bursts_trial() {
  Trial t = synthetic_trial(1000, 12, 5, 0.05);
  for (int f = 0; f < 1000; ++f)
    for (int b : {150, 450, 750}) {
      if (f < b || f >= b + 30) continue;
      const double s = (f - b) / t.rate;
      const double shake = 30 * std::sin(2 * M_PI * 12 * s) * std::sin(M_PI * (f - b) / 30.0);
      for (int m = 0; m < 12; ++m) t.at(f, m, m % 3) += shake * (1 + 0.1 * m);
    }
  return t;
}

TEST(AutoTrust, ASimulatedGapIsAsHardAsItsRealGap) {
  // An 8-frame gap inside a burst: spline is off by several mm there and
  // nearly exact elsewhere. Its simulated gaps are placed where the nearest
  // markers move as hard as they do over the real gap (another burst), so
  // the expectation says what the gap is, not what the quiet frames are.
  Trial t = bursts_trial();
  const Trial truth = t;
  punch(t, 4, 455, 462);
  FillOptions o;
  o.method = Method::Spline;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  ASSERT_TRUE(g.filled) << g.reason;
  const double actual = mean_error(t, truth, 4, 455, 462);
  EXPECT_GT(actual, 2.0);  // the situation is hard for spline
  ASSERT_TRUE(std::isfinite(g.expected_mean));
  EXPECT_GT(g.expected_mean, actual / 3) << "expected " << g.expected_mean << ", actual " << actual;
  EXPECT_LT(g.expected_mean, actual * 3) << "expected " << g.expected_mean << ", actual " << actual;
}

TEST(AutoTrust, AGapOverTheTrialsHardestFramesExpectsWhatTheyMove) {
  // The body turns about a vertical axis (distances kept): slowly, over
  // most of the trial, and in a fast shake over its first 40 frames, over
  // which one marker is missing. No stretch of its measured frames moves as
  // hard, so its simulated gaps (the first right beside the gap) are calm
  // ones; the slow turn covers the same angles, so the fill stays in the
  // measured range and keeps the segment: only the motion of the markers
  // measured over the gap tells how hard it is. The estimate is scaled up by
  // it, and the gap says so.
  constexpr int kFrames = 2400;
  Trial t = synthetic_trial(kFrames, 12, 7, 0.05);
  const auto [cx, cy] = quieten(t, 0.1);  // quiet: a tenth of the synthetic motion
  for (int f = 0; f < kFrames; ++f) {
    const double shake =
        f < 40 ? 0.3 * std::sin(2 * M_PI * 6 * f / t.rate) * std::sin(M_PI * f / 40.0) : 0;
    const double u = std::clamp((f - 200) / 2000.0, 0.0, 1.0);
    turn_about(t, f, cx, cy, shake + 0.3 * std::sin(M_PI * (u - 0.5)));  // -0.3 .. 0.3 rad
  }
  const Trial truth = t;
  punch(t, 6, 0, 35);
  FillOptions o;
  o.method = Method::Pattern;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  ASSERT_TRUE(g.filled) << g.reason;
  const double actual = mean_error(t, truth, 6, 0, 35);
  EXPECT_GT(actual, 5.0);  // the shake is hard to fill
  ASSERT_TRUE(std::isfinite(g.expected_mean));
  EXPECT_GT(g.expected_mean, actual / 2) << "expected " << g.expected_mean << ", actual " << actual;
  const MethodScore* s = score(g, Method::Pattern);
  ASSERT_NE(s, nullptr);
  EXPECT_GE(s->harder, 2.0);
  bool said = false;
  for (const std::string& text : g.warnings) said |= text.find("times harder") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(AutoTrust, EveryMethodThatFillsAloneIsACandidateWithAnEstimate) {
  // 40 markers (120 coordinates), 160 frames, one marker missing for the
  // second half: validation's shorter gaps leave fewer complete frames than
  // coordinates, which must not drop the PCA-based candidates.
  Trial t = synthetic_trial(160, 40, 9);
  punch(t, 5, 80, 159);
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  for (Method m : {Method::Pca, Method::Local, Method::Blend, Method::Rigid, Method::Pattern}) {
    const MethodScore* s = score(g, m);
    ASSERT_NE(s, nullptr) << method_name(m);
    EXPECT_GT(s->simulated, 0) << method_name(m) << ": " << s->note;
  }
  // The end gap: interpolation cannot fill it and the table says why.
  const MethodScore* lin = score(g, Method::Linear);
  ASSERT_NE(lin, nullptr);
  EXPECT_NE(lin->note.find("does not fill this gap"), std::string::npos) << lin->note;
}

TEST(AutoTrust, AutosCandidatesAreTheMethodsAUserRunsAloneFillAndEstimate) {
  // What auto weighs for a gap is what the user gets running that method
  // alone: the same estimate, and for the candidate auto would write the
  // same fill, bit for bit. auto's pca is pca R2 as blend runs it (ridge,
  // borders blended), which `--method pca --pca-as-auto` runs alone.
  struct Case {
    int markers, seed, marker, start, end;
  };
  int held_pca = 0;  // held fills of pca compared
  for (const Case& c : {Case{12, 3, 4, 200, 320}, Case{40, 9, 5, 80, 159}, Case{12, 7, 2, 0, 60}}) {
    Trial gapped = synthetic_trial(c.end < 200 ? 160 : 600, c.markers, c.seed);
    punch(gapped, c.marker, c.start, c.end);
    if (c.markers == 12) punch(gapped, (c.marker + 3) % 12, c.start + 30, c.start + 50);
    Trial t = gapped;
    FillOptions o;
    o.method = Method::Auto;
    o.max_expected_error_mm = 1e-6;  // every fill held: its method and samples said
    Result<FillReport> r = fill(t, o);
    ASSERT_TRUE(r.ok());
    for (const GapResult& g : r->gaps) {
      ASSERT_FALSE(g.filled);
      for (Method m : {Method::Pca, Method::Local, Method::Blend, Method::Rigid, Method::Pattern,
                       Method::Spline, Method::Linear}) {
        const MethodScore* a = score(g, m);
        ASSERT_NE(a, nullptr) << method_name(m);
        Trial single = gapped;
        FillOptions so;
        so.method = m;
        so.pca_as_auto = m == Method::Pca;
        Result<FillReport> sr = fill(single, so);
        ASSERT_TRUE(sr.ok()) << method_name(m);
        const GapResult* sg = nullptr;
        for (const GapResult& x : sr->gaps)
          if (x.gap.marker == g.gap.marker && x.gap.start == g.gap.start) sg = &x;
        ASSERT_NE(sg, nullptr);
        const MethodScore* s = score(*sg, m);
        ASSERT_NE(s, nullptr) << method_name(m);
        // The same simulated gaps, scored alike. auto may raise an estimate
        // further where the better candidates' fills disagree with it (its
        // cross-check), which a method alone has no others for; the model
        // fills here it does not.
        EXPECT_EQ(a->simulated, s->simulated) << method_name(m) << " at " << g.gap.start;
        EXPECT_EQ(a->length, s->length) << method_name(m) << " at " << g.gap.start;
        if (a->simulated > 0) {
          EXPECT_LE(s->mean_error, a->mean_error * (1 + 1e-9))
              << method_name(m) << " at " << g.gap.start;
          if (m == Method::Pca || m == Method::Local || m == Method::Blend)
            EXPECT_NEAR(a->mean_error, s->mean_error, 1e-9 * (1 + a->mean_error))
                << method_name(m) << " at " << g.gap.start;
        }
        if (m != g.held_method || g.held.empty()) continue;
        held_pca += m == Method::Pca;
        ASSERT_TRUE(sg->filled) << method_name(m) << ": " << sg->reason;
        for (int f = g.gap.start; f <= g.gap.end; ++f)
          for (int k = 0; k < 3; ++k)
            ASSERT_EQ(single.at(f, g.gap.marker, k), g.held[(f - g.gap.start) * 3 + k])
                << method_name(m) << " alone writes what auto held, frame " << f;
      }
    }
  }
  EXPECT_GT(held_pca, 0) << "a case where auto's best is pca";
}

TEST(AutoTrust, LongGapsAreJudgedAtTheirLengthAndSaySo) {
  // A marker missing for 3/4 of the trial: simulated gaps can be at most half
  // its measured frames, so the estimate is extrapolated, and says from what.
  Trial t = synthetic_trial(800, 10, 4);
  punch(t, 2, 200, 799);
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  const MethodScore* s = score(g, Method::Pca);
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->extrapolated);
  EXPECT_LE(s->length, 100);
  bool said = false;
  for (const std::string& w : g.warnings) said |= w.find("extrapolated from") != std::string::npos;
  EXPECT_TRUE(!g.filled || said) << "a filled gap on an extrapolated estimate says so";
}

TEST(AutoTrust, AnEdgeGapKeepsItsSimulatedGapsWhenTheMarkerHasManyGaps) {
  // 30 short interior gaps share the marker's 24 simulated gaps (one
  // position each, the last ones none of their own); its end gap still gets
  // two, one beside it and one elsewhere.
  Trial t = synthetic_trial(1200, 10, 4);
  for (int k = 0; k < 30; ++k) punch(t, 3, 60 + 35 * k, 62 + 35 * k);
  punch(t, 3, 1180, 1199);  // 20 frames: room for one-sided ones between the others
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 31u);
  const GapResult& end = r->gaps.back();
  ASSERT_TRUE(end.gap.at_end);
  for (Method m : {Method::Pca, Method::Local, Method::Pattern}) {
    const MethodScore* s = score(end, m);
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(s->simulated, 2) << method_name(m);
  }
  const MethodScore* inner = score(r->gaps.front(), Method::Pca);
  ASSERT_NE(inner, nullptr);
  EXPECT_EQ(inner->simulated, 1) << "the interior gaps share one position each";
}

TEST(AutoTrust, AnEdgeGapsModelFillFarPastItsSimulatedGapsIsNotExpectedToDriftLikeAnInterpolation) {
  // The paper's protocol: a marker measured for its first second only (100
  // of 1000 frames), missing to the end. Its simulated gaps are at most half
  // of that; a model fill reconstructs every frame from its own posture, so
  // its error does not grow with the gap's length as the fit over the short
  // lengths says. The fit over the short lengths is steep here (b = 2: the
  // longer simulated gap also learns from half the frames), and the estimate
  // was 240x the actual error; past 4x its simulated gaps it now grows as
  // length^0.25, and comes out at 17x (blend): still above it.
  Trial t = synthetic_trial(1000, 12, 21);
  const Trial truth = t;
  punch(t, 4, 100, 999);
  for (Method m : {Method::Blend, Method::Local}) {
    Trial single = t;
    const Result<FillReport> r = fill_alone(single, m);
    ASSERT_TRUE(r.ok());
    const GapResult& g = r->gaps[0];
    ASSERT_TRUE(g.filled) << g.reason;
    const MethodScore* s = score(g, m);
    ASSERT_NE(s, nullptr);
    ASSERT_TRUE(s->extrapolated);
    ASSERT_GT(900, 4 * s->length) << "far past its simulated gaps";
    const double actual = mean_error(single, truth, 4, 100, 999);
    EXPECT_LT(g.expected_mean, 25 * actual) << method_name(m);
    EXPECT_GT(g.expected_mean, actual) << method_name(m);
  }
}

TEST(AutoTrust, ADonorMethodMustBeatTheBestModelFillByTheMarginToBeTaken) {
  // The balance trial (Federolf 2013), LELB deleted after 430 of 4300 frames:
  // pattern's estimate (4.2 mm) was a little below local's (4.4), blend's
  // bloated by its pca (17), and pattern, 3.2 mm off, was taken over local,
  // 0.7 mm off. A donor method (rigid, pattern) now has to beat the best
  // model fill by the model average's margin (half its estimate).
  GAPLESS_REQUIRE_DATA(dir);
  Result<Trial> t =
      read_trial(testing::read_file(dir + "/federolf2013/OneLegBalancing_18seconds_noGaps.trc"));
  ASSERT_TRUE(t.ok()) << t.error();
  FillOptions o;
  o.method = Method::Auto;
  Result<Evaluation> e = evaluate_deletion(*t, "LELB", 430, o);
  ASSERT_TRUE(e.ok()) << e.error();
  ASSERT_EQ(e->report.gaps.size(), 1u);
  const GapResult& g = e->report.gaps[0];
  ASSERT_TRUE(g.filled) << g.reason;
  EXPECT_TRUE(g.method == Method::Local || g.method == Method::Blend || g.method == Method::Pca)
      << method_name(g.method) << ": " << g.decision_why;
  EXPECT_LT(e->mean_euclid, 1.5);
}

TEST(AutoTrust, TheSlowerGrowthNeedsAnEdgeGapAndSimulatedGapsOfATenthOfASecond) {
  // The trial of the test above, twice. At 1000 Hz its 50-frame simulated
  // gaps span 0.05 s, too little to vouch for a model fill of 900 frames:
  // the fitted growth stands (the estimate stays above 100x the actual
  // error; with the slower growth it would be 17x). And an interior gap of
  // 900 frames between two measured runs of 50 keeps the interior rule (at
  // least linear growth past 4x): above 5x its actual error (2.7x with the
  // slower growth).
  for (bool fast_rate : {true, false}) {
    Trial t = synthetic_trial(1000, 12, 21);
    if (fast_rate) t.rate = 1000;
    const Trial truth = t;
    const int first = fast_rate ? 100 : 50, last = fast_rate ? 999 : 949;
    punch(t, 4, first, last);
    for (Method m : {Method::Blend, Method::Local}) {
      Trial single = t;
      const Result<FillReport> r = fill_alone(single, m);
      ASSERT_TRUE(r.ok());
      const GapResult& g = r->gaps[0];
      ASSERT_TRUE(g.filled) << g.reason;
      const double actual = mean_error(single, truth, 4, first, last);
      EXPECT_GT(g.expected_mean, (fast_rate ? 100 : 5) * actual)
          << method_name(m) << (fast_rate ? " at 1000 Hz" : " interior");
    }
  }
}

TEST(AutoTrust, AnEdgeGapOnOneSimulatedGapOfItsLengthGetsASecondOpinion) {
  // A 100-frame end gap of a marker measured in 200 frames: one simulated
  // gap of 100 frames fits beside it, no second one (99 frames are left).
  // The estimate also rests on gaps of half its length, and says so.
  FillOptions o;
  o.method = Method::Auto;
  Trial t = synthetic_trial(300, 10, 4);
  punch(t, 3, 200, 299);
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  const GapResult& end = r->gaps.front();
  ASSERT_TRUE(end.gap.at_end);
  for (Method m : {Method::Pca, Method::Local, Method::Blend}) {
    const MethodScore* s = score(end, m);
    ASSERT_NE(s, nullptr) << method_name(m);
    EXPECT_EQ(s->simulated, 1) << method_name(m) << ": one simulated gap of the gap's length";
    EXPECT_EQ(s->length, 100) << method_name(m);
    EXPECT_GE(s->shorter, 1) << method_name(m) << ": and some of half its length";
    EXPECT_EQ(s->shorter_length, 50) << method_name(m);
    EXPECT_FALSE(s->extrapolated) << method_name(m);
    EXPECT_TRUE(std::isfinite(s->mean_error) && s->mean_error > 0) << method_name(m);
  }
  const std::string json = report_json(t, *r, o);
  EXPECT_NE(json.find("\"shorter_simulated\":"), std::string::npos);
  EXPECT_NE(json.find("\"shorter_length\":50"), std::string::npos);

  // Neither an edge gap with room for two of its length nor an interior gap
  // gets one.
  Trial s14 = synthetic_trial(60, 10, 4);
  punch(s14, 3, 46, 59);  // 14 frames, measured in 46
  Result<FillReport> r14 = fill(s14, o);
  ASSERT_TRUE(r14.ok());
  ASSERT_EQ(r14->gaps.size(), 1u);
  Trial in = synthetic_trial(300, 10, 4);
  punch(in, 3, 100, 199);
  Result<FillReport> ri = fill(in, o);
  ASSERT_TRUE(ri.ok());
  ASSERT_EQ(ri->gaps.size(), 1u);
  for (const FillReport* rep : {&*r14, &*ri})
    for (const MethodScore& e : rep->gaps.front().expected)
      EXPECT_EQ(e.shorter, 0) << method_name(e.method);
}

TEST(AutoTrust, FarPastItsSimulatedGapsAnInteriorGapsErrorGrowsAtLeastWithItsLength) {
  // Within 4x of the longest simulated gap, the fitted growth, bounded to [0.5, 2].
  EXPECT_DOUBLE_EQ(error_growth(0.7, 40, 10, true), 0.7);
  EXPECT_DOUBLE_EQ(error_growth(0.1, 40, 10, true), 0.5);
  EXPECT_DOUBLE_EQ(error_growth(3.0, 40, 10, true), 2.0);
  // Past 4x: at least linear for an interior gap (57 frames from 8-frame ones).
  EXPECT_DOUBLE_EQ(error_growth(0.5, 57, 8, true), 1.0);
  EXPECT_DOUBLE_EQ(error_growth(1.6, 57, 8, true), 1.6);
  // An edge gap keeps the fitted growth.
  EXPECT_DOUBLE_EQ(error_growth(0.5, 57, 8, false), 0.5);
}

TEST(AutoTrust, InterpolationOverAShortGapWinsOnItsEstimateAlone) {
  // The model-average prior holds for model fills and for long gaps...
  EXPECT_TRUE(model_average_first(Method::Pattern, 5, 100.0));
  EXPECT_TRUE(model_average_first(Method::Rigid, 5, 100.0));
  EXPECT_TRUE(model_average_first(Method::Spline, 11, 100.0));
  EXPECT_TRUE(model_average_first(Method::Linear, 25, 240.0));
  // ...not for interpolation over a tenth of a second or less.
  EXPECT_FALSE(model_average_first(Method::Spline, 10, 100.0));
  EXPECT_FALSE(model_average_first(Method::Linear, 24, 240.0));
  EXPECT_FALSE(model_average_first(Method::Spline, 6, 65.05));
  // No rate in the file: 10 frames.
  EXPECT_FALSE(model_average_first(Method::Spline, 10, 0.0));
  EXPECT_TRUE(model_average_first(Method::Spline, 11, 0.0));
}

TEST(AutoTrust, AGapThatMovesFarHarderThanItsSimulatedGapsIsHeldWhateverItsEstimate) {
  // The rule: at the scaling's cap, past a tenth of a second.
  MethodScore s;
  s.harder = kHarderCap;
  EXPECT_TRUE(unvouched(s, 11, 100.0));
  EXPECT_FALSE(unvouched(s, 10, 100.0));  // a short gap: interpolation's
  EXPECT_FALSE(unvouched(s, 10, 0.0));
  s.harder = 0.99 * kHarderCap;
  EXPECT_FALSE(unvouched(s, 500, 100.0));

  // A still posture, then a burst of motion while marker 6 is missing (a
  // runner set in the blocks who starts): every simulated gap lies in the
  // still part, where any fill looks good.
  constexpr int kFrames = 1200;
  Trial t = synthetic_trial(kFrames, 12, 3, 0.02);
  const auto [cx, cy] = quieten(t, 0.01);
  for (int f = 900; f < kFrames; ++f)
    turn_about(t, f, cx, cy, 0.6 * std::sin(2 * M_PI * 2 * (f - 900) / t.rate));
  punch(t, 6, 900, 1199);
  FillOptions o;
  o.method = Method::Auto;
  Trial held = t;
  Result<FillReport> r = fill(held, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  const GapResult& g = r->gaps[0];
  EXPECT_FALSE(g.filled);
  EXPECT_TRUE(g.over_limit);
  EXPECT_EQ(g.held_limit_mm, 0.0);
  EXPECT_NE(g.reason.find("times harder than its simulated gaps"), std::string::npos) << g.reason;
  EXPECT_NE(g.reason.find("no simulated gap vouches for a fill there"), std::string::npos);
  EXPECT_EQ(g.held.size(), 300u * 3);
  ASSERT_TRUE(std::isfinite(g.expected_mean));
  EXPECT_LT(g.expected_mean, o.max_expected_error_mm) << "held although under the limit";
  for (const MethodScore& e : g.expected)
    if (e.simulated > 0) EXPECT_EQ(e.harder, kHarderCap);
  for (int f = 900; f < kFrames; ++f) EXPECT_TRUE(held.missing(f, 6));
  // the report says why and the limit it was held to
  const std::string json = report_json(held, *r, o);
  EXPECT_NE(json.find("\"held_limit_mm\":0"), std::string::npos);

  // The user may accept it: written, with a warning that says so.
  o.accept = {{t.markers[6], 900}};
  Trial accepted = t;
  Result<FillReport> a = fill(accepted, o);
  ASSERT_TRUE(a.ok());
  EXPECT_TRUE(a->gaps[0].filled);
  bool said = false;
  for (const std::string& w : a->gaps[0].warnings)
    said |= w.rfind("accepted although held: ", 0) == 0 &&
            w.find("no simulated gap vouches for a fill there") != std::string::npos;
  EXPECT_TRUE(said);
  for (int f = 900; f < kFrames; ++f) EXPECT_FALSE(accepted.missing(f, 6));
}

TEST(AutoTrust, AFillNoOtherCandidateMakesIsHeldToHalfTheLimit) {
  // Two markers: of the candidates only pattern fills an end gap (linear and
  // spline need both sides, pca, rigid, local and blend more markers).
  Trial t = synthetic_trial(600, 2, 5);
  punch(t, 0, 480, 599);
  FillOptions o;
  o.method = Method::Auto;
  o.max_expected_error_mm = 1e9;
  Trial free = t;
  Result<FillReport> r = fill(free, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  ASSERT_TRUE(r->gaps[0].filled) << r->gaps[0].reason;
  ASSERT_EQ(r->gaps[0].method, Method::Pattern);
  int filled = 0;
  for (const MethodScore& e : r->gaps[0].expected) filled += e.note.rfind("does not fill", 0) != 0;
  EXPECT_EQ(filled, 1) << "only pattern fills it";
  const double e = r->gaps[0].expected_mean;  // mm
  ASSERT_TRUE(e > 0 && std::isfinite(e));

  // Under a limit it clears, but not by half: held, with the reason.
  o.max_expected_error_mm = 1.5 * e;
  Trial held = t;
  Result<FillReport> h = fill(held, o);
  ASSERT_TRUE(h.ok());
  const GapResult& g = h->gaps[0];
  EXPECT_FALSE(g.filled);
  EXPECT_TRUE(g.over_limit);
  EXPECT_EQ(g.held_method, Method::Pattern);
  EXPECT_DOUBLE_EQ(g.held_limit_mm, 0.75 * e);
  EXPECT_NE(g.reason.find("(half the limit for a fill with a warning: only pattern fills this "
                          "gap: no other candidate checks its fill)"),
            std::string::npos)
      << g.reason;
  for (int f = 480; f <= 599; ++f) EXPECT_TRUE(held.missing(f, 0));

  // Under twice its expectation: filled, with no such warning.
  o.max_expected_error_mm = 3 * e;
  Trial ok = t;
  Result<FillReport> k = fill(ok, o);
  ASSERT_TRUE(k.ok());
  EXPECT_TRUE(k->gaps[0].filled);
  for (const std::string& w : k->gaps[0].warnings)
    EXPECT_EQ(w.find("no other candidate"), std::string::npos) << w;
}

// A held gap's reason and an accepted one's warning say the limit it was
// held to, which may be half of the fill's and finer than a tenth of a mm.
TEST(AutoTrust, AHeldGapSaysTheLimitItWasHeldTo) {
  EXPECT_EQ(held_reason(Method::Blend, 30.04, 25.0),
            "best candidate blend expects 30.0 mm > limit 25.0 mm");
  EXPECT_EQ(held_reason(Method::Pattern, 14.16, 25.0, "segment length: W"),
            "best candidate pattern expects 14.2 mm > limit 12.5 mm (half the limit for a fill "
            "with a warning: segment length: W)");
  EXPECT_EQ(held_reason(Method::Local, 0.216, 0.3, "the fill jumps 40 ordinary steps"),
            "best candidate local expects 0.2 mm > limit 0.15 mm (half the limit for a fill with "
            "a warning: the fill jumps 40 ordinary steps)");
  EXPECT_EQ(accepted_over(held_reason(Method::Blend, 30.04, 25.0)),
            "accepted over the limit: blend expects 30.0 mm > limit 25.0 mm");
}

TEST(AutoTrust, AHopelessGapStaysAGapAboveTheLimitAndItsFillIsHeld) {
  // Marker 0 wanders on its own (a random walk no other marker follows) and
  // is missing for most of the trial: nothing can predict it.
  Trial t = synthetic_trial(900, 10, 6);
  std::mt19937 rng(4);
  std::normal_distribution<double> step(0, 6.0);
  double p[3] = {0, 0, 0};
  for (int f = 0; f < 900; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, 0, a) = 500 + (p[a] += step(rng));
  punch(t, 0, 300, 899);
  const Trial gapped = t;
  FillOptions o;
  o.method = Method::Auto;
  o.max_expected_error_mm = 5.0;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  EXPECT_FALSE(g.filled);
  EXPECT_TRUE(g.over_limit);
  EXPECT_NE(g.reason.find("expects"), std::string::npos) << g.reason;
  EXPECT_NE(g.reason.find("> limit 5.0 mm"), std::string::npos) << g.reason;
  EXPECT_EQ(g.held_limit_mm, 5.0);
  EXPECT_EQ(g.held.size(), 600u * 3);
  EXPECT_NE(g.held_method, Method::Auto);
  for (int f = 300; f < 900; ++f)
    EXPECT_TRUE(t.missing(f, 0)) << "a gap over the limit stays a gap";
  // Accepted explicitly: the held fill is written, with a warning.
  Trial accepted = gapped;
  o.accept = {{"M1", 300}};
  Result<FillReport> ar = fill(accepted, o);
  ASSERT_TRUE(ar.ok());
  EXPECT_TRUE(ar->gaps[0].filled);
  EXPECT_EQ(ar->gaps[0].method, g.held_method);
  ASSERT_FALSE(ar->gaps[0].warnings.empty());
  EXPECT_NE(ar->gaps[0].warnings.back().find("accepted over the limit"), std::string::npos);
  for (int f = 300; f < 900; ++f)
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(accepted.at(f, 0, a), g.held[(f - 300) * 3 + a])
          << "the held fill is what is written";
  // The user asked for pca alone: it fills, and states its expectation.
  Trial single = gapped;
  FillOptions po;
  po.method = Method::Pca;
  po.validate = true;
  Result<FillReport> pr = fill(single, po);
  ASSERT_TRUE(pr.ok());
  EXPECT_TRUE(pr->gaps[0].filled);
  EXPECT_TRUE(std::isfinite(pr->gaps[0].expected_mean));
}

TEST(AutoTrust, SimulatedGapsLearnFromAsManyFramesAsTheRealFill) {
  // Marker 3 is measured in 40 frames at each end of a 300-frame trial. Its
  // simulated gaps (38 frames, one in each measured run) punched at once
  // would leave 4 frames to learn from, fewer than the PCA takes, and pca,
  // local and blend would have no estimate although the real fill learns
  // from 80. Scored one group at a time, each learns from 42.
  Trial t = synthetic_trial(300, 12, 11);
  punch(t, 3, 40, 259);
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 1u);
  const GapResult& g = r->gaps[0];
  for (Method m : {Method::Pca, Method::Local, Method::Blend}) {
    const MethodScore* s = score(g, m);
    ASSERT_NE(s, nullptr) << method_name(m);
    EXPECT_GT(s->simulated, 0) << method_name(m) << ": " << s->note;
  }
}

TEST(AutoTrust, AFillOutsideTheMeasuredRangeIsNotVouchedForBySimulatedGaps) {
  // Marker 0 stands still (a marker on the floor). The body it is recorded
  // with stays in place (but for its sway) while the marker is measured, then
  // walks 2 m on while it is missing, from frame 500 on. Simulated gaps lie
  // in the first 500 frames, where the models are nearly exact; a model that
  // carries the marker along with the walk is metres off. Its expectation
  // must say so: raised by the excursion outside the measured range, with
  // the reason, and auto does not write it under the limit.
  Trial t = synthetic_trial(800, 12, 5);
  for (int f = 0; f < 800; ++f)
    for (int m = 1; m < 12; ++m)
      for (int a = 0; a < 3; ++a)  // no slow drift, the walk from frame 500 on
        t.at(f, m, a) += -20.0 * f / t.rate + (a == 0 && f > 500 ? 2000.0 * (f - 500) / 300 : 0.0);
  for (int f = 0; f < 800; ++f)
    for (int a = 0; a < 3; ++a)
      t.at(f, 0, a) = (a == 2 ? 20.0 : 0.0) + 0.05 * std::sin(f * 0.37 + a);
  punch(t, 0, 500, 799);
  const Trial gapped = t;
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  for (int f = 500; f < 800 && g.filled; ++f) {
    const double d = std::hypot(t.at(f, 0, 0), t.at(f, 0, 1), t.at(f, 0, 2) - 20.0);
    ASSERT_LT(d, 25.0) << "a fill written by auto is within its limit of the truth, frame " << f;
  }
  // The user asked for pca alone: it fills, and its expectation is the one
  // auto would state for it, with the reason.
  Trial single = gapped;
  FillOptions po;
  po.method = Method::Pca;
  po.validate = true;
  Result<FillReport> pr = fill(single, po);
  ASSERT_TRUE(pr.ok());
  const GapResult& pg = pr->gaps[0];
  ASSERT_TRUE(pg.filled) << pg.reason;
  double actual = 0;
  for (int f = 500; f < 800; ++f)
    actual += std::hypot(single.at(f, 0, 0), single.at(f, 0, 1), single.at(f, 0, 2) - 20.0) / 300;
  ASSERT_GT(actual, 200.0) << "the model carries the still marker along";
  // At least a tenth of the excursion (here nearly all of the error), where
  // the simulated gaps alone expected a few mm.
  EXPECT_GT(pg.expected_mean, 0.09 * actual);
  bool said = false;
  for (const std::string& w : pg.warnings)
    said |= w.find("expected error at least") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_FALSE(g.filled) << "auto wrote " << method_name(g.method);
}

TEST(AutoTrust, ProgressMovesPerMarkerAndCandidateAndEndsAtItsTotal) {
  // On a long trial one marker's validation takes seconds: auto reports a
  // step per marker and candidate, then its fills and its choice, on one
  // scale that only grows and ends at its total.
  Trial t = synthetic_trial(600, 10, 3);
  punch(t, 1, 100, 160);
  punch(t, 4, 300, 340);
  punch(t, 7, 500, 599);
  std::vector<std::pair<int, int>> steps;
  FillOptions o;
  o.method = Method::Auto;
  // A heartbeat (gapless/progress.h) repeats the last update on a slow machine: the
  // steps are the distinct updates.
  Result<FillReport> r = fill(t, o, [&](int done, int total, const std::string&) {
    if (done == 0 && total == 1) return;  // a heartbeat before the first step
    if (steps.empty() || steps.back() != std::make_pair(done, total))
      steps.push_back({done, total});
  });
  ASSERT_TRUE(r.ok());
  // 3 markers x 7 candidates, then 3 steps each for the pca fill, the local
  // fill and the choice.
  const int total = 3 * 7 + 3 * 3;
  ASSERT_GE(steps.size(), static_cast<size_t>(3 * 7 + 3));
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].second, total);
    if (k < 3 * 7) EXPECT_EQ(steps[k].first, static_cast<int>(k) + 1) << "validation steps";
    if (k > 0) EXPECT_GE(steps[k].first, steps[k - 1].first) << "progress never goes back";
  }
  EXPECT_EQ(steps.back().first, total);
}

TEST(AutoTrust, ASingleMethodReportsItsValidationAndItsFillOnOneScale) {
  Trial t = synthetic_trial(600, 10, 3);
  punch(t, 1, 100, 160);
  punch(t, 4, 300, 340);
  for (Method m : {Method::Pca, Method::Local, Method::Rigid}) {
    Trial w = t;
    std::vector<std::pair<int, int>> steps;
    FillOptions o;
    o.method = m;
    o.validate = true;
    ASSERT_TRUE(fill(w, o, [&](int done, int total, const std::string&) {
                  if (done == 0 && total == 1) return;  // heartbeats, as above
                  if (steps.empty() || steps.back() != std::make_pair(done, total))
                    steps.push_back({done, total});
                }).ok());
    ASSERT_GE(steps.size(), 3u) << method_name(m) << ": 2 validation steps and the fill";
    EXPECT_EQ(steps[0], std::make_pair(1, 4)) << method_name(m);
    EXPECT_EQ(steps[1], std::make_pair(2, 4)) << method_name(m);
    for (size_t k = 1; k < steps.size(); ++k) EXPECT_GE(steps[k].first, steps[k - 1].first);
    EXPECT_EQ(steps.back(), std::make_pair(4, 4)) << method_name(m);
  }
}

TEST(AutoTrust, TheLimitMustBePositive) {
  Trial t = synthetic_trial(100, 6);
  punch(t, 0, 10, 20);
  FillOptions o;
  o.method = Method::Auto;
  o.max_expected_error_mm = 0;
  EXPECT_FALSE(fill(t, o).ok());
}

TEST(AutoTrust, AWinnerOverTheModelAverageStatesATemperedExpectation) {
  // A candidate chosen over blend because its estimate was the lowest is
  // drawn towards blend's (most of them by more than 5 %): at least its own,
  // at most twice it, never above blend's. The per-candidate table keeps each
  // candidate's own estimate.
  GAPLESS_REQUIRE_DATA(dir);
  Result<Trial> t = read_trial(testing::read_file(dir + "/btk/Gait.trc"));
  ASSERT_TRUE(t.ok()) << t.error();
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(*t, o);
  ASSERT_TRUE(r.ok()) << r.error();
  int winners = 0, raised = 0;
  for (const GapResult& g : r->gaps) {
    if (!g.filled || g.method == Method::Blend || g.method == Method::Linear ||
        g.method == Method::Spline)
      continue;
    const MethodScore* own = score(g, g.method);
    const MethodScore* blend = score(g, Method::Blend);
    ASSERT_NE(own, nullptr);
    if (!blend || blend->simulated == 0 || !blend->note.empty() ||  // blend did not fill it
        !(blend->mean_error > own->mean_error))
      continue;
    // Blend is the reference only where its fill stays on the body: where a
    // validated candidate's fill left it, the ranking says so by counting
    // fewer candidates ("the lowest of the N validated candidates whose
    // fills stay on the body"; ghost markers of this file).
    int validated = 0;
    for (const MethodScore& e : g.expected) validated += e.simulated > 0 && e.note.empty();
    const std::string phrase = "the lowest of the ";
    const size_t at = g.decision_why.find(phrase);
    if (at != std::string::npos && std::stoi(g.decision_why.substr(at + phrase.size())) < validated)
      continue;
    ++winners;
    const double tol = 1e-9 * own->mean_error;
    EXPECT_GE(g.expected_mean, own->mean_error - tol) << g.gap.start;
    EXPECT_LE(g.expected_mean, 2 * own->mean_error + tol) << g.gap.start;
    EXPECT_LE(g.expected_mean, blend->mean_error + tol) << g.gap.start;
    // The geometric mean of the two, capped at twice its own.
    const double want =
        std::min(2 * own->mean_error, std::sqrt(own->mean_error * blend->mean_error));
    EXPECT_NEAR(g.expected_mean, want, 1e-9 * want) << g.gap.start;
    raised += g.expected_mean > own->mean_error * 1.05;
  }
  EXPECT_GT(winners, 5);
  EXPECT_GT(raised, winners / 2);
}

TEST(AutoTrust, AFillThatBreaksItsSegmentExpectsAtLeastTheBreak) {
  // Six markers of one rigid cluster move along a straight line, except for
  // one bump of 150 mm (frames 250-350). Linear over the bump cuts it off;
  // validation on the straight parts sees nearly exact fills. But the fill's
  // distance to the other cluster markers leaves its measured range, and by
  // the triangle inequality the fill is off by at least that much.
  Trial t;
  t.rate = 100;
  t.units = "mm";
  const double offset[6][3] = {{0, 0, 0},  {60, 0, 0},  {0, 60, 0},
                               {0, 0, 60}, {40, 40, 0}, {0, 40, 40}};
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 0.05);
  for (int m = 0; m < 6; ++m) t.markers.push_back("C" + std::to_string(m + 1));
  const int frames = 600;
  t.xyz.resize(frames * 6 * 3);
  for (int f = 0; f < frames; ++f) {
    t.frame_numbers.push_back(f + 1);
    t.times.push_back(f / t.rate);
    const double bump = f >= 250 && f <= 350 ? 150 * std::sin(M_PI * (f - 250) / 100.0) : 0.0;
    const double path[3] = {2.0 * f, bump, 1000};
    for (int m = 0; m < 6; ++m)
      for (int a = 0; a < 3; ++a) t.at(f, m, a) = path[a] + offset[m][a] + noise(rng);
  }
  const Trial truth = t;
  punch(t, 0, 260, 340);
  // The others miss the frame after it: none is measured through the gap's
  // borders, so linear's estimate cannot come from interpolating them over
  // the same frames (auto.h's proxy_error), and the segment bound is what
  // raises it.
  for (int n = 1; n < 6; ++n) punch(t, n, 341, 341);
  FillOptions o;
  o.method = Method::Linear;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& g = r->gaps[0];
  ASSERT_TRUE(g.filled) << g.reason;
  // The bound, computed here: per frame the largest change of the distance to
  // a cluster marker beyond its measured range, mean over the gap.
  double bound = 0;
  for (int f = 260; f <= 340; ++f) {
    double worst = 0;
    for (int n = 1; n < 6; ++n) {
      const double d0 = std::sqrt(std::pow(offset[n][0], 2) + std::pow(offset[n][1], 2) +
                                  std::pow(offset[n][2], 2));
      double e2 = 0;
      for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, 0, a) - t.at(f, n, a), 2);
      worst = std::max(worst, std::fabs(std::sqrt(e2) - d0) - 1.0);  // 1 mm for the noise
    }
    bound += std::max(0.0, worst) / 81;
  }
  const double actual = mean_error(t, truth, 0, 260, 340);
  EXPECT_GT(bound, 20.0);
  EXPECT_GE(g.expected_mean, bound);
  EXPECT_LE(g.expected_mean, actual);  // a bound, never above the truth
  bool said = false;
  for (const std::string& w : g.warnings) said |= w.find("on its segment") != std::string::npos;
  EXPECT_TRUE(said);
}

// A fill whose checks find it at odds with the trial (a distance to a rigid
// neighbour outside its measured range, a jump at a border, frames that move
// harder than its simulated gaps) is held to half the limit. In
// kineticstoolkit/racing_full.c3d several are (arm markers of a wheelchair
// racer); each is checked, and one of them under a higher limit and accepted.
TEST(AutoTrust, AFillWithAWarningIsHeldToHalfTheLimit) {
  GAPLESS_REQUIRE_DATA(dir);
  Result<Trial> read = read_trial(testing::read_file(dir + "/kineticstoolkit/racing_full.c3d"));
  ASSERT_TRUE(read.ok()) << read.error();
  const Trial gapped = *read;
  const double mm = mm_per_unit(gapped.units);  // the file is in metres
  FillOptions o;
  o.method = Method::Auto;
  Trial t = gapped;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const std::string rule = " mm > limit 12.5 mm (half the limit for a fill with a warning: ";
  const GapResult* g = nullptr;
  int held = 0;
  for (const GapResult& x : r->gaps) {
    if (x.reason.find(rule) == std::string::npos) continue;
    ++held;
    EXPECT_FALSE(x.filled);
    EXPECT_TRUE(x.over_limit);
    EXPECT_EQ(x.held_limit_mm, 12.5);
    EXPECT_GT(x.expected_mean * mm, 12.5) << x.reason;
    EXPECT_LE(x.expected_mean * mm, 25.0) << x.reason;
    for (int f = x.gap.start; f <= x.gap.end; ++f) EXPECT_TRUE(t.missing(f, x.gap.marker));
    ASSERT_EQ(x.held.size(), static_cast<size_t>(x.gap.length()) * 3);
    if (!g) g = &x;
  }
  ASSERT_GT(held, 2);
  ASSERT_NE(g, nullptr);
  const std::string name = gapped.markers[g->gap.marker];
  auto same_gap = [&](const FillReport& rep) -> const GapResult* {
    for (const GapResult& x : rep.gaps)
      if (x.gap.marker == g->gap.marker && x.gap.start == g->gap.start) return &x;
    return nullptr;
  };
  // The warning it was held for, as the reason quotes it.
  const size_t from = g->reason.find(rule) + rule.size();
  const std::string warning = g->reason.substr(from, g->reason.size() - from - 1);
  // Under half a higher limit it is filled, with the fill that was held and
  // its warning.
  Trial higher = gapped;
  o.max_expected_error_mm = 2 * g->expected_mean * mm + 1;
  Result<FillReport> hr = fill(higher, o);
  ASSERT_TRUE(hr.ok());
  const GapResult* h = same_gap(*hr);
  ASSERT_NE(h, nullptr);
  EXPECT_TRUE(h->filled) << h->reason;
  bool warned = false;
  for (const std::string& w : h->warnings) warned |= w == warning;
  EXPECT_TRUE(warned) << warning;
  for (int f = h->gap.start; f <= h->gap.end; ++f)
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(higher.at(f, h->gap.marker, a), g->held[(f - h->gap.start) * 3 + a]);
  // Accepted explicitly under the default limit: written, and said so.
  Trial accepted = gapped;
  o.max_expected_error_mm = kDefaultMaxExpectedErrorMm;
  o.accept = {{name, g->gap.start}};
  Result<FillReport> ar = fill(accepted, o);
  ASSERT_TRUE(ar.ok());
  const GapResult* a = same_gap(*ar);
  ASSERT_NE(a, nullptr);
  EXPECT_TRUE(a->filled);
  const std::string said_as = "accepted over the limit: " + g->reason.substr(std::string("best candidate ").size());
  int said = 0;
  for (const std::string& w : a->warnings) said += w.rfind(said_as, 0) == 0;
  EXPECT_EQ(said, 1) << "once, with the limit it was held to: " << said_as;
  EXPECT_EQ(a->held_limit_mm, 12.5);
}

// The wasm build and the native CLI round differently (libm, contraction);
// a fill must not amplify that. A relative change of 1e-13 in every measured
// sample (far below any file's precision) may move a fill by rounding only.
// Before the PCA's rank-revealing cut, it moved pca fills of Gait.trc by 1 m
// and of sprintbasket.c3d by 0.37 m: the page and the CLI disagreed there.
TEST(Conditioning, FillsDoNotAmplifyRounding) {
  GAPLESS_REQUIRE_DATA(dir);
  // pca: the rank cut; local: constant segment-frame columns; auto: choices
  // between candidates whose estimates tie but for rounding.
  const std::pair<const char*, Method> cases[] = {
      {"btk/Gait.trc", Method::Pca},
      {"kineticstoolkit/sprintbasket.c3d", Method::Pca},
      {"btk/Gait.trc", Method::Local},
      {"btk/Gait.trc", Method::Auto},
      {"kineticstoolkit/racing_full.c3d", Method::Auto}};
  for (const auto& [name, method] : cases) {
    Result<Trial> t = read_trial(testing::read_file(dir + "/" + name));
    ASSERT_TRUE(t.ok()) << name << ": " << t.error();
    Trial a = *t, b = *t;
    for (double& v : b.xyz)
      if (!std::isnan(v)) v *= 1 + 1e-13;
    FillOptions o;
    o.method = method;
    ASSERT_TRUE(fill(a, o).ok());
    ASSERT_TRUE(fill(b, o).ok());
    double worst = 0;
    for (size_t i = 0; i < a.xyz.size(); ++i) {
      ASSERT_EQ(std::isnan(a.xyz[i]), std::isnan(b.xyz[i]))
          << name << " " << method_name(method) << " sample " << i;
      if (!std::isnan(a.xyz[i])) worst = std::max(worst, std::fabs(a.xyz[i] - b.xyz[i]));
    }
    EXPECT_LT(worst * mm_per_unit(t->units), 1e-6) << name << " " << method_name(method);
  }
}

// Counts the warnings of `r` that start with `prefix`.
int warned(const GapResult& r, const std::string& prefix) {
  int n = 0;
  for (const std::string& w : r.warnings) n += w.rfind(prefix, 0) == 0;
  return n;
}

TEST(FillChecks, AFrozenOrConstantFillIsFlaggedWithItsNumbersAndATrueOneIsNot) {
  Trial truth = synthetic_trial(600, 8, 9);
  // M2 rides on M1's segment (a fixed offset): M1's rigid neighbour. M6 has none.
  for (int f = 0; f < 600; ++f)
    for (int a = 0; a < 3; ++a) truth.at(f, 1, a) = truth.at(f, 0, a) + (a == 0 ? 80.0 : 5.0);
  Trial gapped = truth;
  punch(gapped, 0, 200, 319);
  punch(gapped, 5, 200, 319);
  const FillChecks c = fill_checks(gapped, {0, 5});
  ASSERT_FALSE(c.rigid[0].empty());
  ASSERT_EQ(c.rigid[0].front().marker, 1);
  auto check = [&](const Trial& filled, int m) {
    GapResult r;
    r.gap = Gap{m, 200, 319, false, false};
    r.filled = true;
    std::vector<std::string> trial_warnings;
    check_filled_gap(filled, c, r, &trial_warnings);
    return r;
  };
  // The true samples: no flag.
  for (int m : {0, 5}) {
    const GapResult r = check(truth, m);
    EXPECT_EQ(warned(r, "the fill barely moves"), 0) << m;
    EXPECT_EQ(warned(r, "the fill is constant"), 0) << m;
  }
  // Creeping 0.01 mm per frame from the last measured point while M2 moves:
  // frozen (its path against M2's), not constant.
  Trial creeping = gapped, constant = gapped;
  for (int f = 200; f <= 319; ++f)
    for (int m : {0, 5})
      for (int a = 0; a < 3; ++a) {
        creeping.at(f, m, a) = gapped.at(199, m, a) + (a == 0 ? 0.01 * (f - 199) : 0.0);
        constant.at(f, m, a) = gapped.at(199, m, a);
      }
  const GapResult frozen = check(creeping, 0);
  ASSERT_EQ(warned(frozen, "the fill barely moves: 1.2 mm over 120 frames while M2 moves "), 1)
      << (frozen.warnings.empty() ? "" : frozen.warnings.back());
  EXPECT_EQ(warned(frozen, "the fill is constant"), 0);
  // Constant: flagged with or without a rigid neighbour, with the marker's
  // own measured motion as the number.
  char step[64];
  std::snprintf(step, sizeof step, "%.1f mm per frame (median)", c.typical_step[5]);
  for (int m : {0, 5}) {
    const GapResult r = check(constant, m);
    ASSERT_EQ(warned(r, "the fill is constant: 120 frames at one point"), 1) << m;
    if (m == 5) {
      EXPECT_EQ(warned(r, "the fill barely moves"), 0);  // no neighbour to compare with
      EXPECT_NE(r.warnings.back().find(step), std::string::npos) << r.warnings.back();
    }
  }
}

}  // namespace
}  // namespace gapless
