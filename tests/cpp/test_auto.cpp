// Rigid-body and pattern fills, self-validation, the Auto method, continuity.
#include <gtest/gtest.h>

#include <cstring>

#include "gapless/fill.h"
#include "synthetic.h"

namespace gapless {
namespace {

using testing::max_error;
using testing::punch;
using testing::synthetic_trial;

// Four markers on one rigid segment that rotates and translates, plus others.
Trial rigid_trial(int frames) {
  Trial t = synthetic_trial(frames, 8, 31);
  const double local[4][3] = {{0, 0, 0}, {120, 10, 5}, {20, 90, -10}, {60, 40, 70}};
  for (int f = 0; f < frames; ++f) {
    const double a = 0.8 * std::sin(f / 60.0), b = 0.3 * std::cos(f / 45.0);
    // Rotation about z by a, then about x by b.
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    const double origin[3] = {200 + f * 0.5, 100 * std::sin(f / 80.0), 900};
    for (int m = 0; m < 4; ++m) {
      const double* p = local[m];
      const double x1 = ca * p[0] - sa * p[1], y1 = sa * p[0] + ca * p[1], z1 = p[2];
      const double y2 = cb * y1 - sb * z1, z2 = sb * y1 + cb * z1;
      t.at(f, m, 0) = origin[0] + x1;
      t.at(f, m, 1) = origin[1] + y2;
      t.at(f, m, 2) = origin[2] + z2;
    }
  }
  return t;
}

TEST(Rigid, CarriesAMarkerOnARigidSegmentExactly) {
  Trial t = rigid_trial(400);
  const Trial truth = t;
  punch(t, 3, 100, 250);
  punch(t, 2, 390, 399);  // an end gap: one-sided reference
  FillOptions o;
  o.method = Method::Rigid;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  for (const GapResult& g : r->gaps) EXPECT_TRUE(g.filled) << g.reason;
  EXPECT_LT(max_error(t, truth, 3, 100, 250), 1e-6);
  EXPECT_LT(max_error(t, truth, 2, 390, 399), 1e-6);
}

TEST(Local, ReconstructsAMarkerOnARotatingSegmentExactly) {
  // In the segment's own frame the marker does not move: the PCA there
  // returns it nearly exactly (up to what the per-frame centring on the other,
  // non-rigid markers leaves), however the segment rotates during the gap;
  // the global PCA, which sees the rotation, cannot.
  Trial t = rigid_trial(400);
  const Trial truth = t;
  punch(t, 3, 100, 250);
  punch(t, 2, 390, 399);  // an end gap
  Trial global = t;
  FillOptions o;
  o.method = Method::Local;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  for (const GapResult& g : r->gaps) {
    EXPECT_TRUE(g.filled) << g.reason;
    EXPECT_EQ(g.method, Method::Local);
  }
  o.method = Method::Pca;
  ASSERT_TRUE(fill(global, o).ok());
  EXPECT_LT(max_error(t, truth, 3, 100, 250), 0.1);  // mm, on a segment ~120 mm across
  EXPECT_LT(max_error(t, truth, 2, 390, 399), 0.1);
  EXPECT_LT(max_error(t, truth, 3, 100, 250), 0.2 * max_error(global, truth, 3, 100, 250));
}

TEST(Local, NeedsThreeDonorsMeasuredThroughoutTheGap) {
  Trial t = synthetic_trial(300, 4, 37);  // 3 others, one of them also missing
  punch(t, 0, 100, 150);
  punch(t, 1, 120, 130);
  FillOptions o;
  o.method = Method::Local;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  for (const GapResult& g : r->gaps) {
    if (g.gap.marker != 0) continue;
    EXPECT_FALSE(g.filled);
    EXPECT_NE(g.reason.find("segment frame"), std::string::npos) << g.reason;
    for (int f = 100; f <= 150; ++f) EXPECT_TRUE(std::isnan(t.at(f, 0, 0)));
  }
}

TEST(Pattern, FollowsAnOffsetDonorExactly) {
  Trial t = synthetic_trial(300, 6, 41);
  for (int f = 0; f < 300; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, 5, a) = t.at(f, 1, a) + 30.0 * (a + 1);
  const Trial truth = t;
  punch(t, 5, 120, 200);
  FillOptions o;
  o.method = Method::Pattern;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->gaps[0].filled) << r->gaps[0].reason;
  EXPECT_LT(max_error(t, truth, 5, 120, 200), 1e-9);
}

TEST(Validation, ScoresEveryCandidateReproducibly) {
  Trial base = synthetic_trial(1000, 12, 43, 0.3);
  punch(base, 2, 300, 340);
  punch(base, 7, 900, 999);
  FillOptions o;
  o.method = Method::Auto;
  Trial a = base, b = base;
  Result<FillReport> ra = fill(a, o), rb = fill(b, o);
  ASSERT_TRUE(ra.ok() && rb.ok());
  ASSERT_EQ(ra->gaps.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const GapResult& g = ra->gaps[i];
    ASSERT_EQ(g.expected.size(), 7u);  // pca, local, blend, spline, linear, rigid, pattern
    for (size_t k = 0; k < g.expected.size(); ++k) {
      EXPECT_EQ(g.expected[k].mean_error, rb->gaps[i].expected[k].mean_error);  // seeded
      if (g.expected[k].simulated > 0) {
        EXPECT_EQ(g.expected[k].length, g.gap.length());
        EXPECT_LE(g.expected[k].mean_error, g.expected[k].max_error);
      }
    }
  }
  EXPECT_EQ(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * 8), 0);
}

// A trial longer than FillOptions::validation_frames is validated on a
// thinned copy (every k-th frame, and every frame of the simulated gaps and
// their borders) by pca, local and blend: their estimates stay close to the
// whole trial's, the other methods' are the same, and the fills themselves
// never depend on it.
TEST(Validation, ALongTrialIsScoredOnAThinnedCopyAsOnTheWholeTrial) {
  Trial base = synthetic_trial(3000, 12, 53, 0.3);
  punch(base, 2, 500, 540);
  punch(base, 7, 2000, 2150);
  punch(base, 5, 2850, 2999);  // an end gap
  punch(base, 9, 100, 130);    // so marker 9 is gapped in the copy too
  punch(base, 2, 1000, 1001);  // between two kept frames (every 3rd): kept by its borders
  FillOptions whole, thinned;
  whole.validation_frames = 1 << 30;
  thinned.validation_frames = 1000;  // every 3rd frame
  Trial a = base, b = base;
  Result<FillReport> ra = fill(a, whole), rb = fill(b, thinned);
  ASSERT_TRUE(ra.ok() && rb.ok());
  ASSERT_EQ(ra->gaps.size(), rb->gaps.size());
  int model_scores = 0, model_differ = 0;
  for (size_t i = 0; i < ra->gaps.size(); ++i) {
    const GapResult &ga = ra->gaps[i], &gb = rb->gaps[i];
    ASSERT_TRUE(ga.filled && gb.filled) << ga.reason << gb.reason;
    EXPECT_EQ(ga.method, gb.method) << "gap at " << ga.gap.start;
    ASSERT_EQ(ga.expected.size(), gb.expected.size());
    for (size_t k = 0; k < ga.expected.size(); ++k) {
      const MethodScore &sa = ga.expected[k], &sb = gb.expected[k];
      ASSERT_EQ(sa.method, sb.method);
      EXPECT_EQ(sa.simulated, sb.simulated);
      EXPECT_EQ(sa.length, sb.length);
      const bool model =
          sa.method == Method::Pca || sa.method == Method::Local || sa.method == Method::Blend;
      if (model) ASSERT_GT(sa.simulated, 0) << method_name(sa.method) << " gap at " << ga.gap.start;
      if (sa.simulated == 0 || !model) continue;  // (rigid: no marker is rigid with another here)
      ++model_scores;
      model_differ += sa.mean_error != sb.mean_error;
      EXPECT_NEAR(sb.mean_error / sa.mean_error, 1.0, 0.3)
          << method_name(sa.method) << " gap at " << ga.gap.start;
    }
  }
  EXPECT_EQ(model_scores, 15);
  EXPECT_GT(model_differ, 0);  // the thinned copy was used
  // A single method's fill is the same either way; the other methods score
  // on the whole trial, so their estimates are the same too.
  for (Method method : {Method::Local, Method::Linear, Method::Pattern}) {
    FillOptions pw = whole, pt = thinned;
    pw.method = pt.method = method;
    Trial c = base, d = base;
    Result<FillReport> rc = fill(c, pw), rd = fill(d, pt);
    ASSERT_TRUE(rc.ok() && rd.ok());
    EXPECT_EQ(std::memcmp(c.xyz.data(), d.xyz.data(), c.xyz.size() * 8), 0);
    if (method == Method::Local) continue;
    for (size_t i = 0; i < rc->gaps.size(); ++i) {
      ASSERT_EQ(rc->gaps[i].expected.size(), 1u);
      EXPECT_EQ(rc->gaps[i].expected[0].mean_error, rd->gaps[i].expected[0].mean_error);
    }
  }
}

TEST(Auto, PicksTheBestValidatedCandidateAndKeepsMeasuredSamples) {
  Trial t = synthetic_trial(1200, 12, 47, 0.3);
  const Trial truth = t;
  punch(t, 1, 400, 403);    // short: interpolation territory
  punch(t, 4, 500, 700);    // long interior
  punch(t, 9, 1000, 1199);  // end: interpolation impossible
  const Trial gapped = t;
  FillOptions o;
  o.method = Method::Auto;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  for (const GapResult& g : r->gaps) {
    ASSERT_TRUE(g.filled) << g.reason;
    // The chosen method is the one with the lowest expected error, or the
    // model average (blend) when no other expects under half its error (or a
    // model fill, local, over a donor method that does not).
    double best = 1e300, chosen = 1e300;
    Method best_method = Method::Auto;
    for (const MethodScore& s : g.expected) {
      if (s.simulated > 0 && s.mean_error < best) best = s.mean_error, best_method = s.method;
      if (s.method == g.method) chosen = s.mean_error;
    }
    if (g.method != best_method) {
      const bool donor = best_method == Method::Rigid || best_method == Method::Pattern;
      EXPECT_TRUE(g.method == Method::Blend || (donor && g.method == Method::Local))
          << "gap at " << g.gap.start;
      EXPECT_GE(best, 0.5 * chosen) << "gap at " << g.gap.start;
    }
    // The report says auto decided it, and why: the chosen method first,
    // then the rule that chose it.
    EXPECT_EQ(g.decided_by, "auto");
    EXPECT_EQ(g.decision_why.rfind(std::string(method_name(g.method)) + " expects ", 0), 0u)
        << g.decision_why;
    const bool kept_as_average =
        g.decision_why.find("a model fill, kept over ") != std::string::npos;
    EXPECT_EQ(kept_as_average, g.method != best_method) << g.decision_why;
    if (!kept_as_average)
      EXPECT_NE(g.decision_why.find("the lowest of the"), std::string::npos) << g.decision_why;
  }
  EXPECT_NE(r->gaps[2].method, Method::Spline);
  EXPECT_NE(r->gaps[2].method, Method::Linear);
  EXPECT_LT(max_error(t, truth, 9, 1000, 1199), 5.0);
  for (size_t i = 0; i < gapped.xyz.size(); ++i)
    if (!std::isnan(gapped.xyz[i])) ASSERT_EQ(gapped.xyz[i], t.xyz[i]);
}

TEST(Continuity, JumpsAreReportedRelativeToTypicalSteps) {
  Trial t = synthetic_trial(600, 10, 53, 0.05);
  punch(t, 3, 200, 260);
  punch(t, 6, 0, 30);
  FillOptions o;
  o.method = Method::Spline;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  const GapResult& interior = r->gaps[0];
  ASSERT_TRUE(interior.filled);
  EXPECT_TRUE(std::isfinite(interior.jump_start) && std::isfinite(interior.jump_end));
  EXPECT_LT(interior.jump_start, 3.0);  // a spline joins smoothly: about one ordinary step
  EXPECT_LT(interior.jump_end, 3.0);
  EXPECT_GT(interior.jump_start, 0.0);
  EXPECT_FALSE(r->gaps[1].filled);
  EXPECT_TRUE(std::isnan(r->gaps[1].jump_start));
}

TEST(Continuity, BorderBlendingRemovesTheStepOfAModelFill) {
  // A PCA fill of a marker whose relation to the others drifts has a step at
  // the borders; local blends it away, pca (the published method) keeps it.
  Trial t = synthetic_trial(900, 10, 71, 0.05);
  for (int f = 300; f < 600; ++f) t.at(f, 4, 0) += 15.0;  // a shift the other markers do not show
  punch(t, 4, 400, 520);
  punch(t, 2, 850, 899);  // an end gap: one-sided, decays
  FillOptions o;
  o.method = Method::Pca;
  Trial plain = t;
  Result<FillReport> rp = fill(plain, o);
  o.method = Method::Local;
  Trial blended = t;
  Result<FillReport> rb = fill(blended, o);
  ASSERT_TRUE(rp.ok() && rb.ok());
  const GapResult& p = rp->gaps[1];
  const GapResult& b = rb->gaps[1];
  ASSERT_EQ(p.gap.marker, 4);
  ASSERT_TRUE(p.filled && b.filled) << p.reason << b.reason;
  EXPECT_GT(p.jump_start + p.jump_end, 6.0);  // the unblended step is visible
  EXPECT_LT(b.jump_start, 3.0);               // blended: about an ordinary step
  EXPECT_LT(b.jump_end, 3.0);
  const GapResult& end = rb->gaps[0];
  ASSERT_EQ(end.gap.marker, 2);
  EXPECT_TRUE(end.filled) << end.reason;
  EXPECT_LT(end.jump_start, 3.0);
  // Measured samples untouched by the blending.
  for (size_t i = 0; i < t.xyz.size(); ++i)
    if (!std::isnan(t.xyz[i])) ASSERT_EQ(t.xyz[i], blended.xyz[i]);
}

TEST(Auto, ASingleMethodsFillSaysItWasAskedForAndAGapLeftOpenHasOnlyItsReason) {
  Trial t = synthetic_trial(400, 8, 5);
  punch(t, 2, 100, 120);
  punch(t, 5, 380, 399);  // an end gap: linear cannot fill it
  FillOptions o;
  o.method = Method::Linear;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps.size(), 2u);
  EXPECT_TRUE(r->gaps[0].filled);
  EXPECT_EQ(r->gaps[0].decided_by, "auto");
  EXPECT_EQ(r->gaps[0].decision_why, "filled by linear, the method asked for");
  EXPECT_FALSE(r->gaps[1].filled);
  EXPECT_EQ(r->gaps[1].decision_why, "");
  EXPECT_FALSE(r->gaps[1].reason.empty());
}

TEST(Validation, OptionalForASingleMethod) {
  Trial t = synthetic_trial(800, 10, 59);
  punch(t, 2, 300, 350);
  FillOptions o;
  o.method = Method::Pca;
  o.validate = true;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->gaps[0].expected.size(), 1u);
  EXPECT_EQ(r->gaps[0].expected[0].method, Method::Pca);
  EXPECT_GT(r->gaps[0].expected[0].simulated, 0);
  EXPECT_LT(r->gaps[0].expected[0].mean_error, 1.0);
}

}  // namespace
}  // namespace gapless
