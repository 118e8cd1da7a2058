// The auto method (internal to fill.cpp).
//
// Per gap: every candidate (auto_candidates()) fills the gap; the expected
// error of each comes from self-validation (extrapolated to the real length
// where the simulated gaps had to be shorter) and is raised where the
// candidate's fill disagrees with the other candidates' fills by more than
// their own expected errors; candidates drop out when their fill leaves the
// body (see fill_checks.h). The lowest
// expectation wins (the model average first unless another is clearly
// better). A gap whose best expectation is over options.max_expected_error_mm,
// or that no candidate can be vouched for, stays a gap with the reason, and
// the best candidate's fill is held in the report for an explicit accept.
#pragma once

#include <string>
#include <vector>

#include "donor_fill.h"
#include "fill_checks.h"
#include "gapless/fill.h"

namespace gapless {

// Whether auto's model-average prior (kSwitchMargin in auto.cpp) applies
// when `best` has the lowest estimate. Not for interpolation (linear,
// spline) over a gap of at most kShortGapSeconds (kShortGapFrames where the
// file gives no rate): it wins on its estimate alone. Within a tenth of a
// second the motion is what splines follow, the estimate is also checked on
// the neighbours over the same frames where a neighbour qualifies (and kept
// when higher), and the prior cost 6 % of auto's mean error in gaps of up to
// 10 frames on accuracy section 3 (seeds 1-2; spline alone was 10 % better
// than auto there).
constexpr double kShortGapSeconds = 0.1;
constexpr int kShortGapFrames = 10;
bool model_average_first(Method best, int gap_length, double rate);

// Whether no simulated gap vouches for a fill of a gap of `gap_length`
// frames rated `score`: its frames move kHarderCap times harder than its
// simulated gaps' or more (so by how much is unknown), and it is longer than
// kShortGapSeconds. auto holds such a gap whatever its estimate, its best
// fill kept for the user to accept (a burst inside a quiet trial: a runner
// set in the blocks who starts, a stand-up after quiet sitting), unless that
// fill is an interpolation checked on neighbours over the gap's own frames.
bool unvouched(const MethodScore& score, int gap_length, double rate);

// Interpolation's (linear, spline) error over `gap`'s own frames, from the
// nearest markers measured through them, interpolated over the same frames
// (`scratch` a copy of `original`'s coordinates, left as it was); NaN where
// none qualifies or at a trial's end. auto raises an interpolation's
// estimate to it, and so does a validated linear or spline run alone.
double proxy_error(Method method, const Trial& original, Trial& scratch, const Gap& gap,
                   const FillOptions& opt, const DonorStats& stats);
// Raises an estimate (`mean`, `max`, file units) to `proxy` (proxy_error's)
// where that is higher, at float precision as auto compares; `max` by the
// same factor and at least to it. Whether it did.
bool raise_to_proxy(double proxy, double* mean, double* max);
// The warning of an expectation raised to proxy_error (`expected` in file
// units, `mm_per` mm per file unit).
std::string proxy_warning(double expected, double mm_per);

// `checks`: fill_checks of the trial before the fill (fill.cpp computes them
// once for auto's choice and for the checks after it).
Result<FillReport> fill_auto(Trial& trial, const FillOptions& options, const std::vector<Gap>& gaps,
                             const DonorStats& stats, const FillChecks& checks,
                             const ProgressFn& progress);

}  // namespace gapless
