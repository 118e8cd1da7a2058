// PCA gap filling (internal to fill.cpp): Gløersen & Federolf (2016)
// strategies R1/R2 and the original method of Federolf (2013).
#pragma once

#include <vector>

#include "gapless/fill.h"

namespace gapless {

// Fills gaps with options.method Pca or Pca2013. `gaps` are all gaps of the
// trial; one GapResult per gap is appended to `report`. Returns an error only
// for bad options (an unknown neighbour name). With only_marker >= 0 (pca R2
// only), just that marker's gaps are filled and reported. `solver` (pca R2
// only): Ridge replaces the truncated-PCA transform by ridge regression, as
// local runs it (options.solver is local's choice, not read here).
Result<int> pca_fill(Trial& trial, const FillOptions& options, const std::vector<Gap>& gaps,
                     FillReport& report, const ProgressFn& progress, int only_marker = -1,
                     Solver solver = Solver::Pca);

}  // namespace gapless
