// Plausibility of a fill, judged against the marker's own measured samples:
// the step into and out of the gap, and how far the fill leaves the range the
// marker was measured in. Used on every candidate fill by auto, and on the
// final fill of every method for the report.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gapless/fill.h"
#include "gapless/gaps.h"
#include "gapless/trial.h"

namespace gapless {

// A marker whose distance to a gapped marker hardly changes where both are
// measured (the same segment): its measured distance distribution.
struct RigidNeighbour {
  int marker = -1;
  double mean = 0, sd = 0, lo = 0, hi = 0;  // distance, file units
};

// A marker that sits elsewhere on its segment after a gap than before it:
// knocked off and stuck back, or its label moved to another marker while it
// was hidden. Its distances to three neighbours (those they change least
// with over a tenth of a second) are averaged over a tenth of a second on
// each side of the gap; `shift` is the largest change among them (a lower
// bound on how far it moved), `usual` the 95th percentile of the same over
// pairs of windows as far apart elsewhere in the trial (file units). Or (an
// island, island_start >= 0): the few measured frames between two of its
// gaps lie that far off the line between the windows around both, a ghost
// or a swapped label that both fills are anchored to. A fill that joins
// both borders cannot know when during the gap the marker moved: it is off
// by at least a quarter of `moved` from one that moved at once.
struct Relocation {
  int marker = -1, start = -1;
  double shift = 0, usual = 0;
  // How far it moved: the shift of its position in the neighbours' frame
  // where they span one (a change of distances only bounds it from below),
  // at least `shift`.
  double moved = 0;
  int frame[3] = {-1, -1, -1};  // the three neighbours
  int worst = -1;               // the one whose distance changed most
  int island_start = -1, island_end = -1;
  // Or (frozen_start >= 0): the measured frames frozen_start..frozen_end
  // next to the gap hold one exact position while the neighbours move
  // (`moved`: the farthest one of them goes in that time); `shift` and
  // `usual` are not used.
  int frozen_start = -1, frozen_end = -1;
};

struct FillChecks {
  // Per marker: the typical frame-to-frame step (median over consecutive
  // measured frames) and the measured range per axis. NaN for markers that
  // were not asked for or never measured.
  std::vector<double> typical_step;
  std::vector<double> lo, hi;  // markers * 3
  // Per marker: up to kRigidNeighbours rigid neighbours, most rigid first.
  std::vector<std::vector<RigidNeighbour>> rigid;
  // The gaps whose marker moved on its segment (find_relocations).
  std::vector<Relocation> relocations;
};

constexpr int kRigidNeighbours = 3;

FillChecks fill_checks(const Trial& trial, const std::vector<int>& gapped_markers);

// Fills c->relocations for the gaps of `gaps` (by marker, then start) in the
// first `target_frames` frames of the unfilled `trial` (a joined training
// trial is not looked at). A frozen value next to a gap: at least
// kFrozenFrames and half a window of measured frames at one exact position
// while a judge moves over kFrozenMovesMm (judged at the trial's edges too,
// where no expectation is raised: the fill joins one border only). Else, for
// an interior gap, a shift over kRelocationMinMm and over kRelocationFactor
// times its usual value, for a neighbour whose usual value is at most
// kRelocationUsualMm (one that changes its distance more is not on the
// marker's segment: its joint moves, and a burst of motion looks like a
// relocation), with at least kRelocationNull window pairs elsewhere to judge
// by.
constexpr int kFrozenFrames = 3;
constexpr double kFrozenMovesMm = 2.0;
constexpr double kRelocationMinMm = 10.0;
constexpr double kRelocationFactor = 3.0;
constexpr double kRelocationUsualMm = 25.0;
// And the distance is steady beside the gap: on each side it drifts
// between the window next to the gap and the one beyond by under
// 1 / kRelocationSteady of the change (a burst of motion moves it; a
// relocation does not). A side where the marker holds one exact position (a
// value the exporter froze while it was hidden) is not asked to be steady.
constexpr double kRelocationSteady = 3.0;
constexpr int kRelocationNull = 20;
void find_relocations(const Trial& trial, const std::vector<Gap>& gaps, int target_frames,
                      FillChecks* c);
const Relocation* relocation_of(const FillChecks& c, const Gap& gap);

// The steps into and out of `gap` as written in `t` (NaN at trial edges or
// when the marker has no typical step), in multiples of the typical step.
void border_jumps(const Trial& t, const FillChecks& c, const Gap& gap, double* jump_start,
                  double* jump_end);

// Whether a filled sample of `gap` in `t` lies farther than one range of
// motion outside the marker's measured range, on some axis.
bool leaves_range(const Trial& t, const FillChecks& c, const Gap& gap);
// How far a fill of marker `m` (x, y, z per frame) lies outside that box
// (the measured range widened by one range of motion on each side): the mean
// over its samples of the distance to the box, 0 inside it (file units).
double range_excess(const FillChecks& c, int m, const std::vector<double>& xyz);

// Every simulated gap lies inside the marker's measured range, so validation
// says nothing about a fill that leaves it: either the marker went where it
// never went while measured (a runner leaving the volume), or the model
// extrapolates (a static marker carried along with the body, metres off).
// Such a fill is expected to be off by at least kRangeShare of its mean
// excursion outside that box. Raises *mean (and *max with it) to that floor;
// returns whether it did. Auto and the single methods apply the same rule.
constexpr double kRangeShare = 0.1;
bool raise_for_range(double excess, double* mean, double* max);
// The warning for a raised expectation (values in file units).
std::string range_raise_warning(double expected, double excess, double mm_per_unit);

// The segment-length bound. A rigid neighbour's distance to the marker
// stays within its measured range [lo, hi] (it is on the same segment), so
// a fill whose distance to it lies outside that range is off by at least
// the difference. Per frame the largest such excess over the rigid
// neighbours measured there, then the mean over the gap's frames (file
// units; *max_excess the largest). `filled_by_marker`, when `t` is already
// filled: per marker, its gaps sorted by start, where its position is a
// fill, not a measurement (null: `t` is unfilled, its gaps are missing). Every
// simulated gap keeps the segment as measured, so validation cannot see a
// fill that breaks it (a marker seen in 39 frames of a sprint, filled 240 mm
// off with an expectation of 12 mm).
double segment_excess(const Trial& t, const FillChecks& c, const Gap& gap,
                      const std::vector<double>& xyz,
                      const std::vector<std::vector<Gap>>* filled_by_marker,
                      double* max_excess = nullptr);
// Raises *mean to the bound (and *max to the largest excess, if above);
// returns whether the mean rose. Auto and the single methods apply it.
bool raise_for_segment(double mean_excess, double max_excess, double* mean, double* max);
std::string segment_raise_warning(double expected, double mean_excess, double mm_per_unit);
// A raise is said in a warning from this mean excess (mm) on: below it, the
// segment's own measured spread and the noise decide.
constexpr double kSegmentWarnMm = 5.0;

// Whether a fill of `gap` (gap.length() * 3 values) lies off the body:
// in some frame farther from the centroid of the markers measured throughout
// the gap than 1.5 times the marker's largest measured distance from that
// centroid, plus 100 mm. Walking or running carries a marker far outside the
// range it was measured in, but never away from the markers around it; a
// fill that does has drifted. False when fewer than 3 markers are measured
// throughout the gap (nothing to judge by).
struct BodyCheck {
  bool usable = false;
  double limit = 0;              // file units
  std::vector<double> centroid;  // gap.length() * 3
};
// The marker's largest measured distance from the centroid of a set of other
// markers depends only on the marker and the set: gaps that share them share
// it (on a long trial with thousands of gaps, computing it per gap was a
// quarter of auto's time).
struct BodyReachCache {
  std::map<std::vector<int>, double> reach;  // key: marker, then the set
};
BodyCheck body_check(const Trial& t, const Gap& gap, double mm_per_unit,
                     BodyReachCache* cache = nullptr);
bool leaves_body(const BodyCheck& check, const std::vector<double>& fill);

// The warning text for such a fill ("M frames a-b: ...", file frame numbers).
std::string range_warning(const Trial& t, const Gap& gap);

// The checks of a written fill, into its GapResult: the jumps at its borders,
// leaving the measured range, a distance to a rigid neighbour outside its
// measured distribution (a segment-length violation), and a fill that stays
// (nearly) still while its neighbours move. Each warning carries its numbers;
// trial-level warnings go to `trial_warnings`. Returns the first of the
// warnings that say the fill breaks the trial's own geometry (a jump at a
// border, a segment length), empty if none. (Leaving the measured range is
// not one: a marker measured in a tenth of the trial leaves it in a good
// fill; nor is a still fill.)
std::string check_filled_gap(const Trial& t, const FillChecks& c, GapResult& r,
                             std::vector<std::string>* trial_warnings);

// A fill with a warning that says it breaks the trial's geometry (a
// distance to a rigid neighbour outside its measured range, a jump at a
// border, an estimate raised by the first), or whose frames move much harder
// than its simulated gaps', departs from what those could see: they lie
// where the marker and its neighbours were measured. auto writes such a fill
// only under this share of the limit; the user may still accept one (see
// docs/methods.md, "The ceiling"). Leaving the marker's measured range is
// not such a warning: a marker measured in a tenth of the trial leaves it in
// a good fill.
constexpr double kWarnedShare = 0.5;

// The reason of a gap auto holds: "best candidate X expects Y mm > limit Z
// mm", and for a fill held by the warning `warning` (not empty) at
// kWarnedShare of the limit, "(half the limit for a fill with a warning: W)".
std::string held_reason(Method method, double expected_mm, double limit_mm,
                        const std::string& warning = "");
// The reason of a gap auto holds because no simulated gap vouches for its
// fill (unvouched, auto.h): "best candidate X expects Y mm, but the gap's
// frames move more than 10 times harder than its simulated gaps ...".
std::string unvouched_reason(Method method, double expected_mm);
// The warning of a gap the user accepted over its limit: "accepted over the
// limit: X expects Y mm > limit Z mm ...", from its held_reason; for one held
// at any estimate (`unvouched`), "accepted although held: X expects Y mm,
// but ...", from its unvouched_reason.
std::string accepted_over(const std::string& reason, bool unvouched = false);

// Whether the user accepted gap `g` over the limit (FillOptions::accept).
bool accepted(const FillOptions& opt, const Trial& t, const Gap& g);

// auto's last check of a fill it wrote, after check_filled_gap returned
// `warning` (on the trial with every fill in place): a fill expected over
// kWarnedShare of the limit, not accepted by the user, goes back to a gap
// held for review (its samples in `r.held`, the trial's samples missing
// again). Returns whether it did. An accepted one stays, with the warning
// that says so.
bool hold_if_warned(Trial& t, const FillOptions& opt, const std::string& warning, GapResult& r);

}  // namespace gapless
