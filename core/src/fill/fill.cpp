#include "gapless/fill.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "auto.h"
#include "donor_fill.h"
#include "fill_checks.h"
#include "fill_gaps.h"
#include "format_number.h"
#include "gapless/options.h"
#include "gapless/progress.h"
#include "interpolate.h"
#include "methods.h"
#include "pca_fill.h"
#include "suspects.h"
#include "validate.h"

namespace gapless {

int FillReport::filled_count() const {
  int n = 0;
  for (const GapResult& g : gaps) n += g.filled;
  return n;
}

int FillReport::unfilled_count() const { return static_cast<int>(gaps.size()) - filled_count(); }

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

GapResult result_for(const Gap& gap, Method method, const std::string& reason) {
  GapResult r;
  r.gap = gap;
  r.method = method;
  r.filled = reason.empty();
  r.reason = reason;
  return r;
}

// A source that stores coordinates in a limited range (an int16 C3D: a
// multiple of POINT:SCALE within +/-32767 steps; its writers set the scale
// from the recorded range, so a fill past the recorded extremes may not fit)
// keeps such a gap a gap, with the reason; the rest of the file can still be
// written.
void unfill_if_unstorable(Trial& trial, GapResult& r) {
  const SourceInfo& s = trial.source;
  if (!r.filled || !(s.storable_step > 0)) return;
  const Gap& g = r.gap;
  for (int f = g.start; f <= g.end; ++f)
    for (int a = 0; a < 3; ++a) {
      const double v = trial.at(f, g.marker, a);
      if (s.storable(v)) continue;
      clear_gap(trial, g);
      r.filled = false;
      r.reason = "the fill reaches " + format_shortest(v) + " " + trial.units + " (frame " +
                 (trial.frame_numbers.size() == trial.num_frames()
                      ? format_shortest(trial.frame_numbers[f])
                      : std::to_string(f + 1)) +
                 "), beyond " + s.storable_range;
      return;
    }
}

}  // namespace

Result<FillReport> fill(Trial& trial, const FillOptions& options, const ProgressFn& progress) {
  const std::string bad = check_options(options);
  if (!bad.empty()) return make_error(bad);
  if (trial.xyz.size() != trial.num_frames() * trial.num_markers() * 3)
    return make_error("trial data size does not match frames x markers x 3");
  const ProgressScope scope(progress);  // from here (finding the gaps takes time too)
  normalize_missing(trial);
  return fill_gaps(trial, options, find_gaps(trial), static_cast<int>(trial.num_frames()),
                   scope.tracked());
}

// fill() once the gaps are known. fill_trained (train.cpp) passes the gaps
// of the target's frames only, with the training frames joined after them:
// nothing here may treat every missing sample of the trial as a gap.
Result<FillReport> fill_gaps(Trial& trial, const FillOptions& options, const std::vector<Gap>& gaps,
                             int target_frames, const ProgressFn& caller_progress) {
  // Every update goes through the scope, so that heartbeat() in the long
  // loops can repeat the last one (gapless/progress.h).
  const ProgressScope scope(caller_progress);
  const ProgressFn& progress = scope.tracked();
  FillReport report;
  // On the measured data, before any fill; only the target's frames count.
  std::vector<SuspectFrames> suspects;
  for (SuspectFrames& s : find_suspects(trial))
    if (s.start < target_frames) {
      s.end = std::min(s.end, target_frames - 1);
      suspects.push_back(s);
    }
  if (gaps.empty()) {
    report.suspects = std::move(suspects);
    return report;
  }
  const Method method = options.method;
  // Validation places its simulated gaps by the motion of each marker's
  // steadiest neighbours (validate.cpp's Activity), which the stats give.
  const bool validated = options.validate && method != Method::Auto && method != Method::Pca2013 &&
                         !(method == Method::Pca && options.strategy == Strategy::R1);
  const bool needs_stats = method == Method::Rigid || method == Method::Pattern ||
                           method == Method::Local || method == Method::Blend ||
                           method == Method::Auto || validated;
  std::vector<int> gapped;
  for (const Gap& g : gaps)
    if (gapped.empty() || gapped.back() != g.marker) gapped.push_back(g.marker);
  const DonorStats stats = needs_stats ? donor_stats(trial, gapped) : DonorStats{};
  FillChecks checks = fill_checks(trial, gapped);
  find_relocations(trial, gaps, target_frames, &checks);

  std::vector<std::vector<MethodScore>> scores;
  std::vector<double> proxy;  // per gap: a validated interpolation's proxy_error
  // A single method's progress: its validation (a step per marker and
  // candidate), then its fill (the method's own steps, scaled to one per
  // marker), on one scale. Without validation the fill's steps as they are.
  const std::vector<Method> candidates =
      method == Method::Blend ? std::vector<Method>{Method::Pca, Method::Local, Method::Blend}
                              : std::vector<Method>{method};
  const int markers = static_cast<int>(gapped.size());
  const int validation_steps = validated ? markers * static_cast<int>(candidates.size()) : 0;
  const int total = validation_steps + markers;
  const ProgressFn validation_progress = progress_part(progress, 0, validation_steps, total);
  const ProgressFn fill_progress =
      validated ? progress_part(progress, validation_steps, markers, total) : progress;
  // Blend is scored from the pca and local fills of the same simulated gaps,
  // with pca as blend runs it; so is pca as auto runs it.
  const bool pca_as_auto = method == Method::Pca && options.pca_as_auto;
  if (validated)
    scores = self_validate(trial, gaps, candidates, options, stats,
                           method == Method::Blend || pca_as_auto, validation_progress);

  if (method == Method::Auto) {
    Result<FillReport> r = fill_auto(trial, options, gaps, stats, checks, progress);
    if (!r) return r;
    report = std::move(*r);
  } else if (method == Method::Pca || method == Method::Pca2013) {
    // pca as auto runs it (methods.cpp's apply_method): one pass over every
    // gapped marker by the solver, then each filled gap's borders blended.
    Result<int> r = pca_fill(trial, options, gaps, report, fill_progress, -1,
                             pca_as_auto ? options.solver : Solver::Pca);
    if (!r) return make_error(r.error());
    std::sort(report.gaps.begin(), report.gaps.end(), [](const GapResult& a, const GapResult& b) {
      return a.gap.marker != b.gap.marker ? a.gap.marker < b.gap.marker : a.gap.start < b.gap.start;
    });
    // (both lists by marker, then start: one pass matches them)
    if (pca_as_auto && options.blend)
      for (size_t i = 0, j = 0; i < report.gaps.size(); ++i) {
        const Gap& g = report.gaps[i].gap;
        while (j < gaps.size() && (gaps[j].marker < g.marker ||
                                   (gaps[j].marker == g.marker && gaps[j].start < g.start)))
          ++j;
        if (j < gaps.size() && gaps[j].marker == g.marker && gaps[j].start == g.start &&
            report.gaps[i].filled)
          blend_borders(trial, trial, gaps[j], blend_bounds(gaps, j, options.trial_starts));
      }
  } else if (method == Method::Local || method == Method::Blend) {
    // Both write their fills once every PCA is done (blend's pca fills a
    // working copy of its own), so they read and write the trial itself.
    const ProgressFn* as_it_goes =
        method == Method::Local && fill_progress ? &fill_progress : nullptr;
    const std::vector<std::string> reasons =
        apply_method(method, trial, trial, gaps, options, stats, {false, nullptr, as_it_goes});
    for (size_t i = 0; i < gaps.size(); ++i)
      report.gaps.push_back(result_for(gaps[i], method, reasons[i]));
    if (fill_progress) fill_progress(markers, markers, "all gapped markers");
  } else {
    const Trial original = coordinates_only(trial);
    // Interpolation validated alone is judged in its gap's own frames too,
    // as auto judges it (auto.h's proxy_error), on a copy of the measured
    // samples.
    const bool proxied = validated && (method == Method::Linear || method == Method::Spline);
    Trial scratch = proxied ? coordinates_only(original) : Trial{};
    if (proxied) proxy.assign(gaps.size(), kNaN);
    int done = 0;
    for (size_t i = 0; i < gaps.size(); ++i) {
      const Gap& gap = gaps[i];
      if (proxied) proxy[i] = proxy_error(method, original, scratch, gap, options, stats);
      report.gaps.push_back(
          result_for(gap, method, apply_method(method, original, trial, {gap}, options, stats)[0]));
      if (fill_progress && (i + 1 == gaps.size() || gaps[i + 1].marker != gap.marker))
        fill_progress(++done, markers, trial.markers[gap.marker]);
    }
  }
  // Per marker, its gaps by start: there the trial now holds fills (for the
  // segment floor of a validated single method's expectation).
  std::vector<std::vector<Gap>> gaps_by_marker;
  if (!scores.empty()) {
    gaps_by_marker.resize(trial.num_markers());
    for (const Gap& g : gaps) gaps_by_marker[g.marker].push_back(g);
    // (the gaps come by marker, then start: an insertion pass keeps them
    // so in one step per gap, in less wasm code than std::sort's)
    for (std::vector<Gap>& own : gaps_by_marker)
      for (size_t i = 1; i < own.size(); ++i)
        for (size_t j = i; j > 0 && own[j].start < own[j - 1].start; --j)
          std::swap(own[j], own[j - 1]);
  }
  std::vector<std::string> geometry(report.gaps.size());  // per gap: check_filled_gap's
  std::vector<std::pair<size_t, size_t>> added(report.gaps.size(), {0, 0});  // its trial warnings
  for (size_t i = 0; i < report.gaps.size(); ++i) {
    GapResult& r = report.gaps[i];
    if (!scores.empty()) {
      r.expected = scores[i];
      for (MethodScore& s : r.expected) {
        // Filled, as the user asked, with no simulated gap to judge it by:
        // said, so that no one reads the missing number as a good one.
        if (s.method == r.method && s.simulated == 0 && r.filled)
          r.warnings.push_back("no expected error: " +
                               (s.note.empty() ? std::string("no simulated gap could be scored")
                                               : s.note));
        if (s.method == r.method && s.simulated > 0 && r.filled) {
          // (report.gaps are in the order of gaps for these methods)
          const double p = i < proxy.size() ? proxy[i] : kNaN;
          if (raise_to_proxy(p, &s.mean_error, &s.max_error))
            r.warnings.push_back(proxy_warning(p, mm_per_unit(trial.units)));
          std::vector<double> xyz;
          for (int f = r.gap.start; f <= r.gap.end; ++f)
            for (int a = 0; a < 3; ++a) xyz.push_back(trial.at(f, r.gap.marker, a));
          double segment_max = 0;
          const double segment =
              segment_excess(trial, checks, r.gap, xyz, &gaps_by_marker, &segment_max);
          if (raise_for_segment(segment, segment_max, &s.mean_error, &s.max_error) &&
              segment * mm_per_unit(trial.units) >= kSegmentWarnMm)
            r.warnings.push_back(
                segment_raise_warning(s.mean_error, segment, mm_per_unit(trial.units)));
          const double excess = range_excess(checks, r.gap.marker, xyz);
          if (raise_for_range(excess, &s.mean_error, &s.max_error))
            r.warnings.push_back(
                range_raise_warning(s.mean_error, excess, mm_per_unit(trial.units)));
          r.expected_mean = s.mean_error;
          r.expected_max = s.max_error;
          if (s.extrapolated) r.warnings.push_back(extrapolation_warning(s, r.gap.length()));
          add_harder_warning(s, s.mean_error * mm_per_unit(trial.units), &r.warnings);
        }
      }
    }
    unfill_if_unstorable(trial, r);
    if (options.keep_alternatives && method != Method::Auto && r.filled) {
      Alternative own{r.method, {}, r.expected_mean, r.expected_max};
      for (int f = r.gap.start; f <= r.gap.end; ++f)
        for (int a = 0; a < 3; ++a) own.xyz.push_back(trial.at(f, r.gap.marker, a));
      r.alternatives.push_back(std::move(own));
    }
    if (!r.filled) {
      r.jump_start = r.jump_end = kNaN;
      continue;
    }
    const size_t from = report.warnings.size();
    geometry[i] = check_filled_gap(trial, checks, r, &report.warnings);
    added[i] = {from, report.warnings.size()};
  }
  // auto holds a warned fill to half its limit (fill_checks.h), once every
  // fill has been checked with every other in place: no hold depends on the
  // order of the gaps. The trial warnings a held gap's check added go.
  if (method == Method::Auto) {
    std::vector<char> drop(report.warnings.size(), 0);
    for (size_t i = 0; i < report.gaps.size(); ++i)
      if (hold_if_warned(trial, options, geometry[i], report.gaps[i]))
        for (size_t k = added[i].first; k < added[i].second; ++k) drop[k] = 1;
    std::vector<std::string> kept;
    for (size_t k = 0; k < report.warnings.size(); ++k)
      if (!drop[k]) kept.push_back(std::move(report.warnings[k]));
    report.warnings = std::move(kept);
  }
  // Why each gap is as it is (decided_by "auto"): a filled gap says why its
  // method (auto's choice, or the one asked for); an unfilled one's reason
  // says why not, so it has none here.
  for (GapResult& r : report.gaps) {
    if (!r.filled)
      r.decision_why.clear();
    else if (method != Method::Auto)
      r.decision_why = std::string("filled by ") + method_name(r.method) + ", the method asked for";
  }
  report.suspects = std::move(suspects);
  return report;
}

}  // namespace gapless
