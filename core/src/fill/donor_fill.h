// Fills that carry a gapped marker on other markers (internal to fill.cpp):
//  rigid:   the three markers whose distances to it vary least over the trial
//           carry it as a rigid body (Vicon's rigid-body fill idea);
//  pattern: the most correlated marker's motion, offset to match the gap's ends.
#pragma once

#include <string>
#include <vector>

#include "gapless/fill.h"
#include "gapless/gaps.h"
#include "gapless/trial.h"

namespace gapless {

// Pairwise statistics of each gapped marker against every other marker,
// computed once per fill over the frames where both are measured.
struct DonorStats {
  int markers = 0;
  std::vector<int> row_of;      // marker -> row in the tables below, -1 if not gapped
  std::vector<double> dist_sd;  // rows * markers: SD of the distance (NaN: too few frames)
  std::vector<double> corr;     // rows * markers: mean per-axis Pearson correlation
  double max_rigid_sd = 10;     // file units: donors varying more are not "rigid"
};

// A donor for rigid must keep its distance within this SD (mm) over the trial;
// a pattern donor must correlate at least this well.
constexpr double kRigidMaxDistanceSdMm = 10.0;
constexpr double kPatternMinCorrelation = 0.5;

DonorStats donor_stats(const Trial& trial, const std::vector<int>& gapped_markers);

// Each reads measured samples from `src`, writes the gap into `dst` (which may
// be `src`), and returns "" when the gap was filled or the reason it was not.
// `allowed` (optional, per marker) restricts the donors: self-validation uses
// it to give a simulated gap only the donors its real gap has.
std::string fill_rigid(const Trial& src, Trial& dst, const Gap& gap, const DonorStats& stats,
                       const std::vector<char>* allowed = nullptr);
std::string fill_pattern(const Trial& src, Trial& dst, const Gap& gap, const DonorStats& stats,
                         const std::vector<char>* allowed = nullptr);

// local: PCA (R2) in a per-frame segment frame. The three markers whose
// distances to the gapped marker vary least (measured throughout the gap, not
// collinear) define a coordinate system in every frame; all markers are
// expressed in it, the gapped marker is reconstructed there (pca R2's
// weighting, by ridge regression or by the PCA transform: options.solver),
// and mapped back. Rigid motion of the segment is thus removed
// before the PCA sees the data. Gaps (of any markers) that get the same
// segment share one PCA. `allowed[i]` (optional, may be null) restricts the
// donors of gaps[i]. Returns, per gap, "" or the reason it was not filled.
// `progress` (optional) is called after each segment group.
std::vector<std::string> fill_local(const Trial& src, Trial& dst, const std::vector<Gap>& gaps,
                                    const FillOptions& options, const DonorStats& stats,
                                    const std::vector<const std::vector<char>*>& allowed = {},
                                    const ProgressFn& progress = nullptr);

}  // namespace gapless
