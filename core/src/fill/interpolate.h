// Interpolating fills (internal to fill.cpp): linear and cubic spline.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "gapless/fill.h"

namespace gapless {

// Both read measured samples from `src` and write the gap's samples into `dst`
// (which may be `src`), so filled samples never serve as knots for other gaps.
//
// Fills one gap of one marker by linear interpolation between the measured
// samples just before and just after it. Returns "" or the reason it cannot.
std::string fill_linear(const Trial& src, Trial& dst, const Gap& gap);

// Fills one gap with a cubic spline (not-a-knot end conditions, as MATLAB's
// spline/interp1 used in Federolf 2013's Figure 7) through kSplineKnotsPerSide
// measured samples on each side, spaced a third of the gap length apart (at
// least 1 frame). Knots on consecutive frames would let measurement noise set
// the end slopes: on the paper's balance trial that overshoots by up to 10 mm
// on 26-98 frame gaps, against about 1 mm with spaced knots. 3 knots -> the
// parabola through them, 2 -> a line.
// Its knots never cross into another trial (`trial_starts`, see
// FillOptions::trial_starts).
std::string fill_spline(const Trial& src, Trial& dst, const Gap& gap,
                        const std::vector<int>& trial_starts = {});

constexpr int kSplineKnotsPerSide = 3;

// Border blending (after Tits et al. 2018): a model-based fill (pca, local)
// is shifted so it joins the measured samples without a step. The offset at
// each border is the measured neighbour minus the fill stepped one frame
// outward, the step being the mean of the fill's last one and the measured
// one beyond the neighbour (exact for a constant acceleration; the fill's
// own step alone where that is not measured, none for a 1-frame gap); the
// correction ramps linearly from the start
// offset to the end offset across the gap. For a gap touching one end of the
// trial the single offset decays linearly to 0 over kBlendDecaySeconds (20
// frames when the rate is unknown), at most the gap. Reads the measured
// neighbours from `measured`, adjusts the gap's samples in `dst` (which may
// be `measured`). Does nothing to a gap that is not filled in `dst`.
//
// `bounds`: the frames it may read as measured around the gap. A pass that
// fills several gaps into the trial it reads (pca in auto and blend, local)
// must not take a neighbouring gap's fill for a measurement, nor read a
// frame of another trial joined to this one (--train): blend_bounds.
struct BlendBounds {
  int lo = 0, hi = std::numeric_limits<int>::max();
};
void blend_borders(const Trial& measured, Trial& dst, const Gap& gap, BlendBounds bounds = {});
// The bounds for gaps[i] among `gaps` (sorted by marker, then start: the
// other gaps filled in the same pass) and the trials joined at
// `trial_starts`.
BlendBounds blend_bounds(const std::vector<Gap>& gaps, std::size_t i,
                         const std::vector<int>& trial_starts);

constexpr double kBlendDecaySeconds = 0.2;
// blend_borders shrinks an offset no larger than kBlendMissSigmas times how
// far its step-out misses on the kBlendMissFrames measured frames beside the
// border.
constexpr int kBlendMissFrames = 5;
constexpr double kBlendMissSigmas = 2.0;

}  // namespace gapless
