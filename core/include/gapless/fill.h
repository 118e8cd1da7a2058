// Gap filling: PCA (Gløersen & Federolf 2016), the original PCA of Federolf
// (2013), and linear / cubic-spline interpolation.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gapless/gaps.h"
#include "gapless/progress.h"
#include "gapless/result.h"
#include "gapless/trial.h"

namespace gapless {

// Local: pca R2 in a per-frame segment frame of three donor markers (see
// donor_fill.h). Blend: the mean of the (border-blended) pca and local fills,
// a two-model average. Auto picks, per gap, the candidate (Pca R2, Local, Linear,
// Spline, Rigid, Pattern)
// with the lowest self-validated error on this trial (see validate.h).
enum class Method { Pca, Pca2013, Linear, Spline, Rigid, Pattern, Local, Blend, Auto };
enum class Strategy { R1, R2 };

// How the zeros-basis scores are carried into the no-gaps basis.
//  Reference:     T = PC_no-gaps' * PC_zeros, R = M_zeros PC_zeros T PC_no-gaps'
//                 (the published code; depends on the PC vectors' signs, so
//                 Gapless fixes them, see `pca.cpp`).
//  SignInvariant: T = PC_zeros' * PC_no-gaps (the change of basis proper).
enum class Basis { Reference, SignInvariant };

// How PC-vector signs are fixed before the sign-dependent Reference product.
//  MaxAbsPositive (default): every PC vector's largest-magnitude component is
//    positive (ties: the first such component).
//  Aligned: PC_no-gaps as MaxAbsPositive; each PC_zeros vector then takes the
//    sign that makes its dot product with the PC_no-gaps vector of the same
//    rank non-negative (T's diagonal >= 0).
enum class Signs { MaxAbsPositive, Aligned };

// How `local` reconstructs the gapped marker from the others, on pca R2's
// weighted, normalised coordinates in the segment frame, and how the pca
// inside blend and auto does on the same coordinates in the lab frame:
//  Pca:   the truncated-PCA transform of pca R2.
//  Ridge: ridge regression of the marker's coordinates on the others', the
//         penalty chosen by blocked cross-validation over the training frames
//         (see pca_fill.cpp).
// pca run alone (`--method pca`) uses the published PCA, unless pca_as_auto.
enum class Solver { Pca, Ridge };

// The default ceiling on auto's expected mean error (see README, Methods).
constexpr double kDefaultMaxExpectedErrorMm = 25.0;

struct FillOptions {
  Method method = Method::Auto;
  Strategy strategy = Strategy::R2;
  Basis basis = Basis::Reference;
  Signs signs = Signs::MaxAbsPositive;
  double sigma_mm = 200.0;        // weight scale, in mm (converted to file units)
  double gapped_weight = 0.02;    // weight on the gapped marker itself
  double distal_threshold = 0.5;  // R2: relative to mean distance to all markers
  double min_cum_sv = 0.99;       // cumulative singular-value share to keep
  Solver solver = Solver::Ridge;  // local's reconstruction, and pca's in blend and auto
  // pca R2 alone as auto's candidate and blend's component run it: by
  // `solver`, its borders blended. auto's "pca" is this, so that a user can
  // run it alone and get the fill and the expectation auto weighed. Off, pca
  // alone is the published R2 (Gløersen & Federolf 2016).
  bool pca_as_auto = false;
  // pca2013 only:
  std::vector<std::string> near;    // nearest neighbours (weight near_weight)
  std::vector<std::string> second;  // second-nearest (weight second_weight)
  double near_weight = 10.0;
  double second_weight = 5.0;
  int num_pcs = 40;  // pca2013: PCs kept (capped at columns - 3)
  // Self-validation: simulated gaps of each real gap's length, at this many
  // seeded positions per gap where the marker was measured. Always on for
  // Auto; for the other methods only when `validate` is set.
  bool validate = true;
  // Border blending (interpolate.h) of the model-based fills that do not
  // meet the measured samples by construction: local, and pca as auto runs
  // it. The published methods (pca, pca2013) run unblended.
  bool blend = true;
  int validation_positions = 2;
  unsigned seed = 1;
  // On a trial longer than this many frames, pca, local and blend score
  // their simulated gaps on a thinned copy that keeps every frame of the
  // simulated gaps and their borders and every k-th other frame, between half
  // and all of this many of those (validate.cpp): for the estimate only,
  // never for the fill.
  int validation_frames = 10000;
  // Threads the fill may use for its independent pieces (each marker's
  // validation, local's segment PCAs). The result is the same bits for any
  // number, and the same as the page's, which runs on one; so it is no fill
  // option (not in the report, nor in a batch's stamps). Native builds only.
  int threads = 1;
  // Bytes the threads beyond the first may take together for copies of the
  // trial of their own (validation's whole-trial working copies; local's
  // segment-frame copies, which may always take one more trial's worth).
  // Beyond that, fewer threads, or one copy serving the markers in turn.
  size_t thread_copy_bytes = size_t{64} << 20;
  // auto writes no fill whose expected mean error is above this (mm, in any
  // file units); such a gap stays a gap, its best fill held in the report.
  // Single methods fill regardless and report the same kind of expectation.
  double max_expected_error_mm = kDefaultMaxExpectedErrorMm;
  // Gaps the user accepted explicitly (marker name, first frame index): auto
  // writes their best candidate even over the limit, with a warning.
  std::vector<std::pair<std::string, int>> accept;
  // Keep every candidate's fill of each gap in the report (GapResult::
  // alternatives), for a review that may choose another (gapless/review.h).
  bool keep_alternatives = false;
  // Internal, set by fill_trained: the first frame of each training trial
  // joined after the target's frames. A simulated gap never spans one (it
  // would join two recordings as if they were one motion).
  std::vector<int> trial_starts;
};

// One candidate's fill of one gap, kept for review (FillOptions::
// keep_alternatives): what the user may choose instead of auto's choice.
struct Alternative {
  Method method = Method::Pca;
  std::vector<double> xyz;  // gap length * 3, file units
  // The candidate's honest expected mean and max error (file units; NaN if none).
  double expected_mean = std::numeric_limits<double>::quiet_NaN();
  double expected_max = std::numeric_limits<double>::quiet_NaN();
};

// Expected error of one method for one gap, from self-validation (file units).
struct MethodScore {
  Method method = Method::Pca;
  double mean_error = 0;  // mean Euclidean error over the simulated gaps
  double max_error = 0;   // largest Euclidean error in any simulated gap
  int simulated = 0;      // simulated gaps this is based on (0: no estimate)
  int length = 0;         // their length (shorter than the gap when it had to be)
  // The simulated gaps were shorter than the real gap: the error is
  // extrapolated from them to the real length (see validate.cpp).
  bool extrapolated = false;
  // An edge gap with room for only one simulated gap of its length: that
  // one (`simulated` 1) and `shorter` shorter ones of its own, of up to
  // `shorter_length` frames, whose extrapolated error the estimate also rests
  // on (a second opinion, validate.cpp). 0 otherwise.
  int shorter = 0, shorter_length = 0;
  // The estimate was multiplied by this: how much harder the real gap's
  // frames move than its simulated gaps' (1: as hard or easier, or unknown).
  double harder = 1;
  std::string note;  // why there is no estimate, when there is none
};

struct GapResult {
  Gap gap;
  Method method = Method::Pca;
  bool filled = false;
  std::string reason;  // why not filled, bare ("needs data on both sides"); empty when filled
  std::vector<MethodScore> expected;  // self-validation per candidate (may be empty)
  // Step into / out of the filled gap relative to the marker's typical
  // frame-to-frame motion (1 = an ordinary step); NaN at trial edges.
  double jump_start = 0, jump_end = 0;
  // A filled sample lies farther than one range of motion outside the range
  // the marker was measured in (on some axis). Flagged, never clipped.
  bool out_of_range = false;
  // The chosen fill's expected mean and max error (file units; NaN if none).
  double expected_mean = std::numeric_limits<double>::quiet_NaN();
  double expected_max = std::numeric_limits<double>::quiet_NaN();
  // What a lab should check about this gap (extrapolated estimate, candidates
  // that disagree, a fill outside the measured range, a jump at a border).
  std::vector<std::string> warnings;
  // auto left the gap for review: its best expectation is over the limit,
  // or no simulated gap vouches for the fill.
  bool over_limit = false;
  // The limit it was held to (or, accepted by the user, written over), in
  // mm: FillOptions::max_expected_error_mm, half of it for a fill with a
  // warning, or 0 for a fill no simulated gap vouches for (docs/methods.md);
  // NaN otherwise.
  double held_limit_mm = std::numeric_limits<double>::quiet_NaN();
  // For a gap auto left although a candidate filled it: that candidate's
  // fill (length() * 3 values), for the user to accept explicitly.
  Method held_method = Method::Auto;
  std::vector<double> held;
  // With FillOptions::keep_alternatives: every candidate that filled the gap
  // (for a single method, its own fill), in candidate order.
  std::vector<Alternative> alternatives;
  // Who decided the outcome: "auto" (the fill itself) or "user" (a review,
  // gapless/review.h), what ("" = the fill's own outcome, "accepted",
  // "rejected", "no-data", "chosen") and why.
  std::string decided_by = "auto";
  std::string decision;
  std::string decision_why;
  // fill_trained: the training trials in which this gap's marker is measured:
  // the models learnt from them and the expected error rests on this trial
  // plus them (empty: on this trial alone).
  std::vector<std::string> trained_on;
};

// Frames where a measured marker lies far from its reconstruction from the
// other markers (a swap, a ghost, a marker knocked loose): listed, never
// changed.
struct SuspectFrames {
  int marker = -1;
  int start = 0, end = 0;   // 0-based frame indices, inclusive
  double max_distance = 0;  // largest distance from the reconstruction (file units)
  double typical = 0;       // the marker's median distance (file units)
};

struct FillReport {
  std::vector<GapResult> gaps;
  std::vector<SuspectFrames> suspects;
  std::vector<std::string> warnings;
  int pcs_used = 0;  // last PCA's number of PCs (diagnostic)
  // fill_trained: the names of the training trials used (empty otherwise).
  std::vector<std::string> trained_on;
  int filled_count() const;
  int unfilled_count() const;
};

// A fill's progress: ProgressFn (gapless/progress.h), called as its steps
// (a marker's validation of a candidate, a marker's fill) are done, and
// again by heartbeats between them.

// Fills the gaps of `trial` in place. Only missing samples are written;
// every measured sample stays bit-identical. Gaps that cannot be filled stay
// NaN and carry a reason in the report. Errors are for bad options
// (e.g. an unknown neighbour name), not for unfillable gaps.
Result<FillReport> fill(Trial& trial, const FillOptions& options,
                        const ProgressFn& progress = nullptr);

// A trial of the same subject and marker set whose frames help fill another
// (fill_trained). `name` is how the report names it (a file name).
struct TrainingTrial {
  std::string name;
  const Trial* trial = nullptr;
};

// fill() with the frames of other trials joined to train on: the models are
// fitted, and the simulated gaps of self-validation placed, on the target's
// frames and the training trials' frames together. Training markers are
// matched to the target's by name and converted to its units; markers the
// target does not have are ignored, and a target marker a training trial
// lacks is missing in all its frames there. Only the target's gaps are
// filled and only the target is changed (its measured samples bit-identical;
// its frame count unchanged). Errors: a training trial that shares no marker
// with the target, a null trial, and fill()'s own.
Result<FillReport> fill_trained(Trial& target, const std::vector<TrainingTrial>& training,
                                const FillOptions& options, const ProgressFn& progress = nullptr);

// The method's option name ("pca", "auto", ...; see options.h).
const char* method_name(Method method);
// Parses a method's option name; false when unknown.
bool parse_method(const std::string& text, Method* method);

}  // namespace gapless
