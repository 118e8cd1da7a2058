// Plausibility of a fill, judged against the marker's own measured samples:
// the step into and out of the gap, and how far the fill leaves the range the
// marker was measured in. Used on every candidate fill by auto, and on the
// final fill of every method for the report.
#pragma once

#include <string>
#include <vector>

#include "fill.h"
#include "gaps.h"
#include "trial.h"

namespace gapless {

struct FillChecks {
  // Per marker: the typical frame-to-frame step (median over consecutive
  // measured frames) and the measured range per axis. NaN for markers that
  // were not asked for or never measured.
  std::vector<double> typical_step;
  std::vector<double> lo, hi;  // markers * 3
  // Per frame: the centroid of the markers measured in it (NaN when none);
  // per marker: its largest measured distance from that centroid.
  std::vector<double> centroid;  // frames * 3
  std::vector<double> reach;     // markers
  double mm_per_unit = 1.0;
};

FillChecks fill_checks(const Trial& trial, const std::vector<int>& gapped_markers);

// The steps into and out of `gap` as written in `t` (NaN at trial edges or
// when the marker has no typical step), in multiples of the typical step.
void border_jumps(const Trial& t, const FillChecks& c, const Gap& gap, double* jump_start,
                  double* jump_end);

// Whether a filled sample of `gap` in `t` lies farther than one range of
// motion outside the marker's measured range, on some axis.
bool leaves_range(const Trial& t, const FillChecks& c, const Gap& gap);

// Whether a filled sample of `gap` lies off the body: farther from the
// frame's centroid of measured markers than 1.5 times the marker's measured
// reach plus 100 mm. Walking or running carries a marker far outside the
// range it was measured in, but never away from the body; a fill that does
// has drifted.
bool leaves_body(const Trial& t, const FillChecks& c, const Gap& gap);

// The warning text for such a fill ("M frames a-b: ...").
std::string range_warning(const Trial& t, const Gap& gap);

}  // namespace gapless
