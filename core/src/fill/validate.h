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

// The warning for an estimate extrapolated from shorter simulated gaps to
// a gap of `gap_length` frames.
std::string extrapolation_warning(const MethodScore& score, int gap_length);

// Warns when the estimate was scaled up by at least kHarderWarn because the
// real gap moves harder than its simulated gaps (MethodScore::harder), and the
// gap's expectation is at least kHarderWarnMm (below it, the scaled number
// says all there is).
constexpr double kHarderWarn = 2.0;
constexpr double kHarderWarnMm = 2.0;
void add_harder_warning(const MethodScore& score, double expected_mm,
                        std::vector<std::string>* warnings);

// The candidates Auto chooses from.
const std::vector<Method>& auto_candidates();

}  // namespace gapless
