#include "gapless/review.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fill_checks.h"
#include "gapless/report.h"
#include "methods.h"

namespace gapless {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Alternative* alternative(const GapResult& r, Method m) {
  for (const Alternative& a : r.alternatives)
    if (a.method == m) return &a;
  return nullptr;
}

// The gap as a fill now holds it: status, expectation and checks reset.
// `checks` are the measured trial's (as the fill's own: fill.cpp computes
// them before filling, so a jump counts the marker's measured steps).
// `warnings`: the fill's own, before the checks of the written fill.
void refill(Trial& t, const FillChecks& checks, GapResult& r, Method m,
            const std::vector<double>& xyz, double mean, double max,
            std::vector<std::string> warnings, std::vector<std::string>* trial_warnings) {
  copy_in(t, r.gap, xyz);
  r.filled = true;
  r.reason.clear();
  r.method = m;
  r.expected_mean = mean;
  r.expected_max = max;
  r.warnings = std::move(warnings);
  check_filled_gap(t, checks, r, trial_warnings);
}

}  // namespace

const char* decision_name(Decision d) {
  switch (d) {
    case Decision::Keep:
      return "keep";
    case Decision::Accept:
      return "accept";
    case Decision::Reject:
      return "reject";
    case Decision::NoData:
      return "no-data";
    case Decision::Choose:
      return "choose";
  }
  return "?";
}

bool parse_decision(const std::string& text, Decision* out) {
  for (Decision d :
       {Decision::Keep, Decision::Accept, Decision::Reject, Decision::NoData, Decision::Choose})
    if (text == decision_name(d)) {
      *out = d;
      return true;
    }
  return false;
}

Result<Trial> apply_decisions(const Trial& unfilled, FillReport& report,
                              const std::vector<GapDecision>& decisions) {
  Trial t = unfilled;
  normalize_missing(t);
  // The measured trial's checks for the markers a decision refills.
  std::vector<int> refilled;  // each marker once
  for (const GapDecision& d : decisions)
    if (d.gap < report.gaps.size() && (d.what == Decision::Accept || d.what == Decision::Choose) &&
        std::find(refilled.begin(), refilled.end(), report.gaps[d.gap].gap.marker) ==
            refilled.end())
      refilled.push_back(report.gaps[d.gap].gap.marker);
  FillChecks checks = fill_checks(t, refilled);
  // The refilled markers' gaps, in the report's order (by marker, then
  // start, as the fill found them).
  std::vector<Gap> theirs;
  for (const GapResult& r : report.gaps)
    if (std::find(refilled.begin(), refilled.end(), r.gap.marker) != refilled.end())
      theirs.push_back(r.gap);
  find_relocations(t, theirs, static_cast<int>(t.num_frames()), &checks);
  // The fill as it was: every filled gap written from its kept fill.
  for (const GapResult& r : report.gaps) {
    if (!r.filled) continue;
    const Alternative* own = alternative(r, r.method);
    if (!own) return make_error("the fill kept no alternatives to review (keep_alternatives)");
    copy_in(t, r.gap, own->xyz);
  }
  for (const GapDecision& d : decisions) {
    if (d.gap >= report.gaps.size())
      return make_error("decision for gap " + std::to_string(d.gap) + ": there are only " +
                        std::to_string(report.gaps.size()) + " gaps");
    GapResult& r = report.gaps[d.gap];
    const std::string marker = unfilled.markers[r.gap.marker];
    // The file's own frame numbers, as the page and the CLI show the gap.
    const std::string at = marker + " frames " + file_frame(unfilled, r.gap.start) + "-" +
                           file_frame(unfilled, r.gap.end);
    for (int f = r.gap.start; f <= r.gap.end; ++f)
      if (!unfilled.missing(f, r.gap.marker))
        return make_error("decision for " + at + ": the trial has measured samples there");
    switch (d.what) {
      case Decision::Keep:
        continue;
      case Decision::Accept: {
        if (r.filled) break;  // already filled: accepting confirms it
        if (r.held_method == Method::Auto || r.held.empty())
          return make_error("decision for " + at + ": no fill was held back to accept");
        // As `--accept` writes it (auto.cpp): the fill that was held, with
        // the expectation and the warnings it was held with, and why it was
        // held, then the checks of the written fill.
        std::vector<std::string> warnings = r.warnings;
        warnings.push_back(accepted_over(r.reason, r.held_limit_mm == 0));
        const Method m = r.held_method;
        const std::vector<double> held = r.held;
        refill(t, checks, r, m, held, r.expected_mean, r.expected_max, std::move(warnings),
               &report.warnings);
        r.over_limit = false;
        r.held_method = Method::Auto;
        r.held.clear();
        break;
      }
      case Decision::Choose: {
        const Alternative* alt = alternative(r, d.method);
        if (!alt)
          return make_error("decision for " + at + ": " + method_name(d.method) +
                            " did not fill this gap");
        const Alternative chosen = *alt;
        clear_gap(t, r.gap);
        refill(t, checks, r, chosen.method, chosen.xyz, chosen.expected_mean, chosen.expected_max,
               {}, &report.warnings);
        break;
      }
      case Decision::Reject:
        clear_gap(t, r.gap);
        r.filled = false;
        r.reason = "rejected by the user";
        r.jump_start = r.jump_end = kNaN;
        break;
      case Decision::NoData:
        clear_gap(t, r.gap);
        r.filled = false;
        r.reason = "marked as no data by the user";
        r.jump_start = r.jump_end = kNaN;
        break;
    }
    r.decided_by = "user";
    r.decision = d.what == Decision::Accept   ? "accepted"
                 : d.what == Decision::Reject ? "rejected"
                 : d.what == Decision::NoData ? "no-data"
                                              : "chosen";
    r.decision_why = d.why;
    if (!d.why.empty() && !r.filled) r.reason += ": " + d.why;
  }
  return t;
}

}  // namespace gapless
