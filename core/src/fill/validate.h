// Self-validation (internal to the fill).
//
// For each real gap, gaps of the same length are punched into the same
// marker where it was measured (seeded, reproducible positions), filled with
// each candidate, and compared with the measured samples: the expected error
// of that method for that gap on this trial.
#pragma once

#include <string>
#include <vector>

#include "donor_fill.h"
#include "methods.h"
#include "gapless/fill.h"

namespace gapless {

// Expected errors per gap (same order as `gaps`) for each of `candidates`;
// pca scored blended (as auto runs it) when `pca_blended`.
std::vector<std::vector<MethodScore>> self_validate(
    const Trial& trial, const std::vector<Gap>& gaps, const std::vector<Method>& candidates,
    const FillOptions& options, const DonorStats& stats, bool pca_blended,
    const ProgressFn& progress);

// The exponent b of the error's growth with length (error ~ length^b) used to
// extrapolate an estimate from simulated gaps of at most `longest` frames to a
// gap of `length`: the one `fitted` over the simulated lengths, never below 0.5
// (a drift that does not grow with length is the exception, and assuming it
// would make a long gap look as safe as a short one) nor above 2. Far past
// its simulated gaps (over 4x), an interior gap (a marker measured only in
// short runs, a flickering one) gets at least 1: the growth fitted over short
// lengths, where the fills interpolate, says little about the drift of a long
// fill. On accuracy section 3 (seeds 1-2) such gaps were filled with a median
// actual / expected of 0.85 (4-8x) and 1.23 (over 8x), 5.6 and 11 % of their
// samples in gaps more than 3x + 2 mm off. (An edge gap extrapolates from its
// half-of-the-measured-frames cap, and comes out pessimistic already.)
double error_growth(double fitted, int length, int longest, bool interior);

// An edge gap's model fill (pca, local, blend: every frame reconstructed from
// its own posture, not carried from the gap's border) far past its longest
// simulated gap: beyond kEdgeModelKnee times that length, its error grows on
// as length^kEdgeModelFarGrowth at most, where that simulated gap spans at
// least kEdgeModelMinSeconds (kEdgeModelMinFrames where the file gives no
// rate). A simulated gap of an edge gap is at most half of the marker's
// measured frames, and the longer it is the fewer frames its model learns
// from, so the growth fitted over its lengths mixes the gap's length with
// the training frames the real fill has and the simulated one lacks. On
// accuracy section 3 (seeds 1-2), blend's estimates of edge gaps extrapolated
// 4-10x came out at a median actual / expected of 0.11, over 10x 0.07, with
// none of their samples in gaps more than 3x + 2 mm off; the paper protocol's
// 10 %-kept deletions (a 0.5-1 s measured start) were held at 3-9x their
// actual error. Below kEdgeModelMinSeconds the simulated gaps say too little
// for that: a 0.05 s one let a 147-frame pca fill through 54 mm off.
constexpr double kEdgeModelKnee = 4.0;
constexpr double kEdgeModelFarGrowth = 0.25;
constexpr double kEdgeModelMinSeconds = 0.1;
constexpr int kEdgeModelMinFrames = 10;

// The warning for an estimate extrapolated from shorter simulated gaps to
// a gap of `gap_length` frames.
std::string extrapolation_warning(const MethodScore& score, int gap_length);

// Warns when the estimate was scaled up by at least kHarderWarn because the
// real gap moves harder than its simulated gaps (MethodScore::harder), and the
// gap's expectation is at least kHarderWarnMm (below it, the scaled number
// says all there is).
constexpr double kHarderWarn = 2.0;
constexpr double kHarderWarnMm = 2.0;
// The scaling stops here: a gap that moves this much harder than its
// simulated gaps (a burst beside a still posture) moves at least this much
// harder, and how its error grows past the simulated gaps' is unknown.
constexpr double kHarderCap = 10.0;
void add_harder_warning(const MethodScore& score, double expected_mm,
                        std::vector<std::string>* warnings);

// The candidates Auto chooses from.
const std::vector<Method>& auto_candidates();

}  // namespace gapless
