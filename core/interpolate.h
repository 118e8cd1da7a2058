// Interpolating fills (internal to fill.cpp): linear and cubic spline.
#pragma once

#include <string>

#include "fill.h"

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
std::string fill_spline(const Trial& src, Trial& dst, const Gap& gap);

constexpr int kSplineKnotsPerSide = 3;

}  // namespace gapless
