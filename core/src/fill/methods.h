// One dispatcher for every fill method: applies a method to gaps of a trial.
// Used by the single-method fill (fill.cpp), auto (auto.cpp) and
// self-validation (validate.cpp), so a method runs the same way in all three.
#pragma once

#include <string>
#include <vector>

#include "donor_fill.h"
#include "gapless/fill.h"

namespace gapless {

// How a method is run beyond its options.
struct MethodRun {
  // pca as auto and blend run it: its borders blended into the measured
  // samples (interpolate.h) and its reconstruction by FillOptions::solver
  // (ridge by default, as local's). pca alone runs as published: the
  // truncated-PCA transform, unblended.
  bool pca_blended = false;
  // Donor markers the method may use (per marker, 1 = allowed); null = all.
  const std::vector<char>* allowed_donors = nullptr;
  // pca and local: called as they go (per marker, per segment group).
  const ProgressFn* progress = nullptr;
};

// One method applied to `gaps` of `src`, written into `dst`: returns, per gap,
// "" when filled or the (bare) reason. Pca (R2) works in place: `src` must be
// `dst`, and it fills every gap of the gaps' markers.
std::vector<std::string> apply_method(Method method, const Trial& src, Trial& dst,
                                      const std::vector<Gap>& gaps, const FillOptions& options,
                                      const DonorStats& stats, const MethodRun& run = {});

// A part of a fill on the whole fill's progress scale: the part's own
// progress (done of its total) as `span` steps after `base`, of `total`.
// Empty when `progress` is.
ProgressFn progress_part(const ProgressFn& progress, int base, int span, int total);

// Only the coordinates, names, units and rate: what the fills read and write.
Trial coordinates_only(const Trial& trial);

// A gap's samples of marker g.marker (length() * 3 values, frame by frame)
// out of `t`, and back into it.
void copy_out(const Trial& t, const Gap& g, std::vector<double>* out);
void copy_in(Trial& t, const Gap& g, const std::vector<double>& xyz);
// The gap's samples of marker g.marker in `t` missing (NaN) again.
void clear_gap(Trial& t, const Gap& g);

// Blend's two-model average of a pca and a local fill.
inline double blend_average(double pca, double local) { return 0.5 * (pca + local); }

}  // namespace gapless
