// A review of a fill (gapless/review.h): each decision changes only its gap,
// measured samples stay bit-identical, and the report says who decided.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "gapless/fill.h"
#include "gapless/options.h"
#include "gapless/report.h"
#include "gapless/review.h"
#include "gapless/io.h"
#include "synthetic.h"
#include "test_data.h"

namespace gapless {
namespace {

using testing::punch;
using testing::synthetic_trial;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Reviewed {
  Trial unfilled, filled;
  FillReport report;
};

Reviewed fill_for_review(double limit_mm = 25) {
  Reviewed r;
  r.unfilled = synthetic_trial(600, 10, 21);
  punch(r.unfilled, 2, 100, 140);
  punch(r.unfilled, 5, 300, 309);
  punch(r.unfilled, 7, 450, 520);
  r.filled = r.unfilled;
  FillOptions o = default_options();
  o.keep_alternatives = true;
  o.max_expected_error_mm = limit_mm;
  Result<FillReport> rep = fill(r.filled, o);
  EXPECT_TRUE(rep.ok()) << rep.error();
  r.report = *rep;
  return r;
}

TEST(Review, KeepingEveryGapReproducesTheFill) {
  Reviewed r = fill_for_review();
  ASSERT_EQ(r.report.gaps.size(), 3u);
  for (const GapResult& g : r.report.gaps) {
    ASSERT_TRUE(g.filled) << g.reason;
    EXPECT_GE(g.alternatives.size(), 3u);  // auto keeps every candidate that filled it
  }
  Result<Trial> t = apply_decisions(r.unfilled, r.report, {});
  ASSERT_TRUE(t.ok()) << t.error();
  for (size_t i = 0; i < t->xyz.size(); ++i)
    ASSERT_TRUE(same_bits(t->xyz[i], r.filled.xyz[i])) << i;
}

TEST(Review, EachDecisionChangesOnlyItsGap) {
  Reviewed r = fill_for_review();
  Result<Trial> t = apply_decisions(r.unfilled, r.report,
                                    {{0, Decision::Reject, Method::Auto, "marker fell off"},
                                     {1, Decision::Choose, Method::Linear, ""},
                                     {2, Decision::NoData, Method::Auto, ""}});
  ASSERT_TRUE(t.ok()) << t.error();
  // Measured samples: bit-identical.
  for (size_t i = 0; i < t->xyz.size(); ++i)
    if (!std::isnan(r.unfilled.xyz[i])) ASSERT_TRUE(same_bits(t->xyz[i], r.unfilled.xyz[i])) << i;
  // Rejected and no-data gaps stay gaps.
  for (int f = 100; f <= 140; ++f) EXPECT_TRUE(t->missing(f, 2));
  for (int f = 450; f <= 520; ++f) EXPECT_TRUE(t->missing(f, 7));
  // The chosen method's fill is linear interpolation, as linear alone writes it.
  Trial linear = r.unfilled;
  FillOptions lo;
  lo.method = Method::Linear;
  lo.validate = false;
  ASSERT_TRUE(fill(linear, lo).ok());
  for (int f = 300; f <= 309; ++f)
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(t->at(f, 5, a), linear.at(f, 5, a));
  const GapResult& g0 = r.report.gaps[0];
  EXPECT_FALSE(g0.filled);
  EXPECT_EQ(g0.decided_by, "user");
  EXPECT_EQ(g0.decision, "rejected");
  EXPECT_EQ(g0.reason, "rejected by the user: marker fell off");
  EXPECT_EQ(r.report.gaps[1].method, Method::Linear);
  EXPECT_EQ(r.report.gaps[1].decision, "chosen");
  EXPECT_EQ(r.report.gaps[2].decision, "no-data");
  const std::string json = report_json(*t, r.report, default_options());
  EXPECT_NE(json.find("\"status\":\"not filled: rejected by the user: marker fell off\""),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"decided_by\":\"user\",\"decision\":\"chosen\""), std::string::npos);
  EXPECT_EQ(json.find("\"decided_by\":\"auto\""), std::string::npos);  // every gap decided
}

TEST(Review, AHeldFillCanBeAcceptedAndABadDecisionIsAnError) {
  // A limit no fill meets: auto holds every fill back.
  Reviewed r = fill_for_review(1e-6);
  ASSERT_FALSE(r.report.gaps[0].filled);
  ASSERT_TRUE(r.report.gaps[0].over_limit);
  Result<Trial> t =
      apply_decisions(r.unfilled, r.report, {{0, Decision::Accept, Method::Auto, ""}});
  ASSERT_TRUE(t.ok()) << t.error();
  for (int f = 100; f <= 140; ++f) EXPECT_FALSE(t->missing(f, 2));
  EXPECT_TRUE(t->missing(300, 5));  // the others stay held
  EXPECT_TRUE(r.report.gaps[0].filled);
  EXPECT_EQ(r.report.gaps[0].decision, "accepted");
  FillReport copy = r.report;
  EXPECT_FALSE(apply_decisions(r.unfilled, copy, {{7, Decision::Reject, Method::Auto, ""}}).ok());
  // A decision on samples the trial has measured names the gap by the file's
  // frame numbers (here from 1001), as the page and the CLI show it.
  Trial measured = r.unfilled;
  for (int a = 0; a < 3; ++a) measured.at(460, 7, a) = 1.0;
  measured.frame_numbers.resize(measured.num_frames());
  for (size_t f = 0; f < measured.frame_numbers.size(); ++f) measured.frame_numbers[f] = 1001.0 + f;
  Result<Trial> bad = apply_decisions(measured, copy, {{2, Decision::Reject, Method::Auto, ""}});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "decision for M8 frames 1451-1521: the trial has measured samples there");
  EXPECT_FALSE(
      apply_decisions(r.unfilled, copy, {{1, Decision::Choose, Method::Pca2013, ""}}).ok());
}

// Accepting a held fill in a review writes what `--accept` writes: the same
// samples, the expectation and warnings it was held with plus the reason it
// was held, and the checks of the written fill counted in the measured
// trial's steps. (The review took the candidate's own, unscaled estimate,
// dropped the warnings and counted jumps in the filled trial's steps: on
// sprintbasket.c3d an accepted gap read 0.95 mm where --accept said 1.90 mm,
// and a jump of 36 steps where --accept said 184.)
TEST(Review, AcceptingAHeldFillIsWhatAcceptWrites) {
  GAPLESS_REQUIRE_DATA(dir);
  Result<Trial> read = read_trial(testing::read_file(dir + "/kineticstoolkit/sprintbasket.c3d"));
  ASSERT_TRUE(read.ok()) << read.error();
  FillOptions o = default_options();
  o.keep_alternatives = true;
  Trial filled = *read;
  Result<FillReport> rep = fill(filled, o);
  ASSERT_TRUE(rep.ok()) << rep.error();
  int tried = 0;
  for (size_t i = 0; i < rep->gaps.size() && tried < 4; ++i) {
    const GapResult& held = rep->gaps[i];
    if (held.filled || !held.over_limit || held.held.empty()) continue;
    ++tried;
    FillReport reviewed = *rep;
    Result<Trial> t = apply_decisions(*read, reviewed, {{i, Decision::Accept, Method::Auto, ""}});
    ASSERT_TRUE(t.ok()) << t.error();
    FillOptions accepting = o;
    accepting.accept = {{read->markers[held.gap.marker], held.gap.start}};
    Trial cli = *read;
    Result<FillReport> want = fill(cli, accepting);
    ASSERT_TRUE(want.ok());
    const GapResult &a = reviewed.gaps[i], &w = want->gaps[i];
    ASSERT_EQ(w.gap.start, held.gap.start);
    ASSERT_TRUE(w.filled) << w.reason;
    EXPECT_TRUE(a.filled);
    EXPECT_EQ(a.method, w.method);
    EXPECT_TRUE(same_bits(a.expected_mean, w.expected_mean)) << a.expected_mean << " " << w.expected_mean;
    EXPECT_TRUE(same_bits(a.expected_max, w.expected_max));
    EXPECT_EQ(a.warnings, w.warnings);
    EXPECT_EQ(a.over_limit, w.over_limit);
    EXPECT_TRUE(same_bits(a.jump_start, w.jump_start) || (std::isnan(a.jump_start) && std::isnan(w.jump_start)));
    EXPECT_TRUE(same_bits(a.jump_end, w.jump_end) || (std::isnan(a.jump_end) && std::isnan(w.jump_end)));
    for (int f = held.gap.start; f <= held.gap.end; ++f)
      for (int k = 0; k < 3; ++k)
        ASSERT_TRUE(same_bits(t->at(f, held.gap.marker, k), cli.at(f, held.gap.marker, k)));
    EXPECT_EQ(a.decision, "accepted");
  }
  EXPECT_GT(tried, 0);
}

}  // namespace
}  // namespace gapless

namespace gapless {
namespace {

TEST(Suspects, AMarkerKnockedLooseIsListedAndNothingIsChanged) {
  Trial t = testing::synthetic_trial(1500, 12, 31);
  Trial clean = t;
  FillOptions o;
  o.method = Method::Linear;
  o.validate = false;
  Result<FillReport> none = fill(clean, o);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->suspects.empty()) << none->suspects.size() << " suspects on clean data";
  // Marker 3 knocked 60 mm off in frames 700-709 (a ghost, a loose marker).
  for (int f = 700; f <= 709; ++f) t.at(f, 3, 0) += 60;
  const Trial before = t;
  Result<FillReport> r = fill(t, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->suspects.size(), 1u);
  const SuspectFrames& q = r->suspects[0];
  EXPECT_EQ(q.marker, 3);
  EXPECT_EQ(q.start, 700);
  EXPECT_EQ(q.end, 709);
  EXPECT_GT(q.max_distance, 40.0);
  EXPECT_LT(q.typical, 2.0);
  for (size_t i = 0; i < t.xyz.size(); ++i) ASSERT_TRUE(same_bits(t.xyz[i], before.xyz[i]));
  const std::string json = report_json(t, *r, o);
  EXPECT_NE(json.find("\"suspect_frames\":[{\"marker\":\"M4\",\"start\":700,\"end\":709,"
                      "\"first_frame\":701,\"last_frame\":710"),
            std::string::npos)
      << json;
}

}  // namespace
}  // namespace gapless
