// fill()'s body once the gaps are known (internal to the fill).
#pragma once

#include <vector>

#include "gapless/fill.h"

namespace gapless {

// Fills `gaps` of `trial` (options checked, missing samples normalised).
// Frames from `target_frames` on are training frames (fill_trained): they
// fit the models and hold simulated gaps, but none of their missing samples
// is a gap, and suspect frames are listed for the frames before them only.
Result<FillReport> fill_gaps(Trial& trial, const FillOptions& options, const std::vector<Gap>& gaps,
                             int target_frames, const ProgressFn& progress);

}  // namespace gapless
