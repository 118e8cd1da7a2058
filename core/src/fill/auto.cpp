// auto: per gap, every candidate method fills it, each fill is checked
// against the marker's measured samples and the other candidates' fills, and
// the one with the lowest honest expected error is written, unless even that
// expectation is over the limit. See auto_fill.h.
#include "auto.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <utility>

#include "fill_checks.h"
#include "gapless/progress.h"
#include "validate.h"

namespace gapless {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The model average (blend, else pca) stays first unless another candidate's
// expected error is below kSwitchMargin times its own: each expectation rests
// on a few simulated gaps, so small differences are noise, and on the paper's
// balance trial choosing on them alone picked rigid or pattern for long gaps
// where they drift. A donor method (rigid, pattern) must beat the best model
// fill (blend, local or pca) by the same margin: on the balance trial with
// LELB deleted after 430 frames pattern (expected 4.2 mm, actual 3.2) won on
// its estimate over local (4.4, actual 0.7); on accuracy section 3 (5 seeds)
// this took the filled samples in gaps more than 3x + 2 mm off from 0.80 to
// 0.72 %, auto's mean from 3.21 to 3.18 mm, at 43.5 -> 43.4 % filled.
constexpr double kSwitchMargin = 0.5;

// Expectations are compared at float precision (7 digits): two candidates
// whose estimates tie but for rounding (a one-frame gap that several methods
// fill alike) must not be ordered by the rounding, or builds that round
// differently (native and wasm) would choose differently.
float key(double v) { return static_cast<float>(v); }

// One candidate's fill of one gap.
struct Candidate {
  Method method = Method::Pca;
  std::string why;          // "" when it filled the gap
  std::vector<double> xyz;  // gap.length() * 3
  MethodScore score;        // from self-validation (file units)
  double expected = kNaN;   // honest expected mean error (file units)
  double expected_max = kNaN;
  double disagreement = kNaN;  // median distance to the others beyond their own error
  bool off_body = false;
  double excess = 0;    // mean distance outside the measured range widened by one range
  bool ranged = false;  // the expectation was raised for leaving the measured range
  double segment = 0, segment_max = 0;  // segment_excess (file units)
  bool segmented = false;               // the expectation was raised to the segment-length bound
  bool proxied = false;  // the expectation comes from neighbours over the same frames
  // Interpolation checked on neighbours over the gap's own frames (proxy_error
  // found one): checked where the gap moves, not only where its simulated
  // gaps do.
  bool checked_in_gap = false;
  bool filled() const { return why.empty(); }
  bool estimated() const { return std::isfinite(expected); }
};

double mean_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  const size_t n = a.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    double e2 = 0;
    for (int k = 0; k < 3; ++k) e2 += std::pow(a[i * 3 + k] - b[i * 3 + k], 2);
    s += std::sqrt(e2);
  }
  return n ? s / static_cast<double>(n) : 0.0;
}

// Validation sees simulated gaps elsewhere in the trial; the real gap may be
// harder (the only step of a foot inside a quiet trial). The other candidates'
// fills of the real gap tell: by the triangle inequality, c's true mean error
// is at least its mean distance to k's fill minus k's own error. The lower
// median of that bound over the candidates that expect to be better than c
// is robust to a few bad ones, and raises c's expectation when most disagree.
void cross_check(std::vector<Candidate>& cs) {
  std::vector<double> base(cs.size());
  for (size_t i = 0; i < cs.size(); ++i) base[i] = cs[i].expected;
  for (size_t i = 0; i < cs.size(); ++i) {
    Candidate& c = cs[i];
    if (!c.filled()) continue;
    // Only candidates that expect to be better than c testify against it: a
    // poor candidate's disagreement says as much about itself.
    std::vector<double> bounds;
    for (size_t j = 0; j < cs.size(); ++j)
      if (j != i && cs[j].filled() && std::isfinite(base[j]) &&
          (!std::isfinite(base[i]) || key(base[j]) < key(base[i])))
        bounds.push_back(mean_distance(c.xyz, cs[j].xyz) - base[j]);
    if (bounds.empty()) continue;
    std::sort(bounds.begin(), bounds.end());
    c.disagreement = std::max(0.0, bounds[(bounds.size() - 1) / 2]);
    if (!c.estimated()) continue;
    if (key(c.disagreement) > key(c.expected)) {
      const double factor = c.expected > 0 ? c.disagreement / c.expected : 1.0;
      c.expected_max =
          c.expected > 0 ? c.expected_max * factor : std::max(c.expected_max, c.disagreement);
      c.expected = c.disagreement;
    }
  }
}

// What validation cannot see counts against a fill: leaving the measured
// range, and breaking the segment (fill_checks.h).
void range_penalty(std::vector<Candidate>& cs) {
  for (Candidate& c : cs) {
    if (!c.estimated()) continue;
    c.segmented = raise_for_segment(c.segment, c.segment_max, &c.expected, &c.expected_max);
    c.ranged = raise_for_range(c.excess, &c.expected, &c.expected_max);
  }
}

// Interpolation sees only the marker's own samples at the gap's borders, so
// its simulated gaps elsewhere say little about this gap: the motion inside
// it is what matters. The nearest markers that are measured through the gap
// moved with the marker, and their truth is known: interpolating them over
// the same frames gives the error the situation implies. Mean over up to
// kProxies of them; NaN when none qualifies.
constexpr int kProxies = 3;

std::string mm_text(double file_units, double mm_per) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", file_units * mm_per);
  return buf;
}

}  // namespace

double proxy_error(Method method, const Trial& original, Trial& scratch, const Gap& gap,
                   const FillOptions& opt, const DonorStats& stats) {
  if (gap.at_start || gap.at_end) return kNaN;
  const int markers = static_cast<int>(original.num_markers());
  const int before = gap.start - 1, after = gap.end + 1;
  std::vector<std::pair<double, int>> near;
  for (int d = 0; d < markers; ++d) {
    if (d == gap.marker) continue;
    bool ok = true;
    for (int f = before; f <= after && ok; ++f) ok = !original.missing(f, d);
    if (!ok) continue;
    double dist = 0;
    for (int f : {before, after}) {
      double e2 = 0;
      for (int a = 0; a < 3; ++a)
        e2 += std::pow(original.at(f, d, a) - original.at(f, gap.marker, a), 2);
      dist += std::sqrt(e2);
    }
    near.push_back({dist, d});
  }
  std::sort(near.begin(), near.end());
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < near.size() && n < kProxies; ++i) {
    Gap g = gap;
    g.marker = near[i].second;
    if (!apply_method(method, original, scratch, {g}, opt, stats, {true})[0].empty()) continue;
    double e = 0;
    for (int f = g.start; f <= g.end; ++f) {
      double e2 = 0;
      for (int a = 0; a < 3; ++a) {
        e2 += std::pow(scratch.at(f, g.marker, a) - original.at(f, g.marker, a), 2);
        scratch.at(f, g.marker, a) = original.at(f, g.marker, a);
      }
      e += std::sqrt(e2);
    }
    sum += e / g.length();
    ++n;
  }
  return n ? sum / n : kNaN;
}

bool raise_to_proxy(double proxy, double* mean, double* max) {
  if (!(key(proxy) > key(*mean))) return false;  // (NaN: no proxy)
  *max *= *mean > 0 ? proxy / *mean : 1.0;
  *max = std::max(*max, proxy);
  *mean = proxy;
  return true;
}

std::string proxy_warning(double expected, double mm_per) {
  return "expected error from the nearest markers interpolated over the same frames (" +
         mm_text(expected, mm_per) + " mm)";
}

namespace {

bool rankable(const Candidate& c) { return c.filled() && c.estimated() && !c.off_body; }

bool is_model_fill(Method m) { return m == Method::Blend || m == Method::Local || m == Method::Pca; }

// The model average auto prefers: blend, else pca, among the rankable
// candidates; null if neither is.
const Candidate* model_average(const std::vector<Candidate>& cs) {
  for (Method prior : {Method::Blend, Method::Pca})
    for (const Candidate& c : cs)
      if (c.method == prior && rankable(c)) return &c;
  return nullptr;
}

// Candidates in order: validated and on the body first, by
// expected error (with the model-average prior), then the others.
std::vector<const Candidate*> ranked(const std::vector<Candidate>& cs, const Gap& gap,
                                     double rate) {
  std::vector<const Candidate*> good;
  for (const Candidate& c : cs)
    if (rankable(c)) good.push_back(&c);
  std::stable_sort(good.begin(), good.end(), [](const Candidate* a, const Candidate* b) {
    return key(a->expected) < key(b->expected);
  });
  if (const Candidate* prior = model_average(cs)) {
    auto it = std::find(good.begin(), good.end(), prior);
    if (model_average_first(good.front()->method, gap.length(), rate) &&
        !(key(good.front()->expected) < key(kSwitchMargin * prior->expected)))
      std::rotate(good.begin(), it, it + 1);
  }
  // Nor is a donor method (rigid, pattern) taken over the best model fill
  // (blend, local, pca: the first of them in this order) unless it beats it
  // by kSwitchMargin too.
  if (!good.empty() &&
      (good.front()->method == Method::Rigid || good.front()->method == Method::Pattern))
    for (auto it = good.begin() + 1; it != good.end(); ++it)
      if (is_model_fill((*it)->method)) {
        if (!(key(good.front()->expected) < key(kSwitchMargin * (*it)->expected)))
          std::rotate(good.begin(), it, it + 1);
        break;
      }
  return good;
}

// The chosen candidate, when validation ranked it below the model average,
// won because its estimate was the lowest of several, each from a few
// simulated gaps: the lowest of noisy estimates is biased low (on the
// benchmark a local chosen this way was off by 2.6x its estimate, the
// model average's own estimate by 1.1x). Its stated expectation is drawn
// towards the model average's: their geometric mean. Interpolation
// is left alone: its short gaps' estimates are checked on the neighbours
// (proxy_error) and already err high. At most kTemperCap times its own: a
// winner far below the average (rigid on a sprinter's segment, where the
// average drifts by metres) is a different fill, not a lucky draw, and the
// benchmark's winners were off by 1.4-2.9x, not more, at the median.
constexpr double kTemperCap = 2.0;

// The chosen candidate's stated expectation (mean, max): its own, or, tempered.
std::pair<double, double> tempered(const std::vector<Candidate>& cs, const Candidate& chosen) {
  const std::pair<double, double> own{chosen.expected, chosen.expected_max};
  if (chosen.method == Method::Linear || chosen.method == Method::Spline) return own;
  const Candidate* p = model_average(cs);
  if (!p || p == &chosen || !(chosen.expected > 0) || !(key(p->expected) > key(chosen.expected)))
    return own;
  // sqrt, not pow: correctly rounded everywhere, so the CLI and the wasm
  // build state the same number.
  const double mean =
      std::min(kTemperCap * chosen.expected, std::sqrt(chosen.expected * p->expected));
  return {mean, chosen.expected_max * (mean / chosen.expected)};
}

// The first warning of `best`'s own that holds it to kWarnedShare of the
// limit (empty if none): the estimate raised by the segment, the harder
// motion, no other candidate to check it against. The checks of the written
// fill follow in fill() (hold_if_warned).
std::string warned_check(const Candidate& best, const std::vector<Candidate>& cs,
                         const GapResult& r, double mm) {
  if (best.segmented && best.segment * mm >= kSegmentWarnMm)
    return segment_raise_warning(best.segment, best.segment, mm);
  std::vector<std::string> harder;
  add_harder_warning(best.score, r.expected_mean * mm, &harder);
  if (!harder.empty()) return harder.front();
  // A fill no other candidate makes is checked by nothing but its simulated
  // gaps (cross_check needs another): on accuracy section 3 (5 seeds), a
  // third of the samples of such fills expected at 12.5-25 mm lay in gaps
  // more than 25 mm off, against 2 % where three or more candidates filled.
  int filled = 0;
  for (const Candidate& c : cs) filled += c.filled();
  if (filled == 1)
    return "only " + std::string(method_name(best.method)) +
           " fills this gap: no other candidate checks its fill";
  return std::string();
}

// Why auto chose order.front() (the report's decision_why): the lowest
// expected error among the validated candidates on the body, or the model
// average kept over a single method that does not beat it by kSwitchMargin.
// Each candidate's own expectation, before tempered().
std::string choice_why(const std::vector<const Candidate*>& order, double mm) {
  const Candidate& best = *order.front();
  const Candidate* lowest = &best;
  for (const Candidate* c : order)
    if (key(c->expected) < key(lowest->expected)) lowest = c;
  std::string why =
      std::string(method_name(best.method)) + " expects " + mm_text(best.expected, mm) + " mm";
  if (order.size() == 1) return why + ", the only validated candidate whose fill stays on the body";
  if (lowest != &best)
    return why + ": a model fill, kept over " + method_name(lowest->method) + " (" +
           mm_text(lowest->expected, mm) +
           " mm), which does not expect under half of it: a lower estimate of one method rests "
           "on a few simulated gaps";
  return why + ", the lowest of the " + std::to_string(order.size()) +
         " validated candidates whose fills stay on the body (next: " +
         method_name(order[1]->method) + ", " + mm_text(order[1]->expected, mm) + " mm)";
}

// Why no candidate filled the gap, said once per distinct reason.
std::string unfilled_reason(const std::vector<Candidate>& cs) {
  std::string pca_why, rigid_why;
  for (const Candidate& c : cs) {
    if (c.method == Method::Pca) pca_why = c.why;
    if (c.method == Method::Rigid) rigid_why = c.why;
  }
  if (pca_why == rigid_why && !pca_why.empty()) return pca_why;
  if (rigid_why.empty() && !pca_why.empty()) return "pca: " + pca_why;
  if (pca_why.empty() && !rigid_why.empty()) return "rigid: " + rigid_why;
  if (!pca_why.empty()) return "pca: " + pca_why + "; rigid: " + rigid_why;
  return "no candidate method could fill it";
}

// Longer than kShortGapSeconds (kShortGapFrames without a rate). In double:
// no cast of a huge rate (the readers only refuse rates <= 0).
bool longer_than_short(int gap_length, double rate) {
  return rate > 0 ? gap_length > kShortGapSeconds * rate : gap_length > kShortGapFrames;
}

}  // namespace

bool model_average_first(Method best, int gap_length, double rate) {
  if (best != Method::Linear && best != Method::Spline) return true;
  return longer_than_short(gap_length, rate);
}

bool unvouched(const MethodScore& score, int gap_length, double rate) {
  return score.harder >= kHarderCap && longer_than_short(gap_length, rate);
}

Result<FillReport> fill_auto(Trial& trial, const FillOptions& opt, const std::vector<Gap>& gaps,
                             const DonorStats& stats, const FillChecks& checks,
                             const ProgressFn& progress) {
  const std::vector<Method>& methods = auto_candidates();
  std::vector<int> gapped;
  for (const Gap& g : gaps)
    if (gapped.empty() || gapped.back() != g.marker) gapped.push_back(g.marker);
  // One progress scale for all of auto: the validation (a step per marker
  // and candidate), the pca and the local fill of the real gaps (a step per
  // marker each, reported as they go), then the choice (a step per marker).
  const int markers = static_cast<int>(gapped.size());
  const int validation_steps = markers * static_cast<int>(methods.size());
  const int total = validation_steps + 3 * markers;
  const ProgressFn validation_progress = progress_part(progress, 0, validation_steps, total);
  const ProgressFn pca_progress = progress_part(progress, validation_steps, markers, total);
  const ProgressFn local_progress =
      progress_part(progress, validation_steps + markers, markers, total);
  const std::vector<std::vector<MethodScore>> scores =
      self_validate(trial, gaps, methods, opt, stats, true, validation_progress);
  // `trial` holds only measured samples whenever a candidate fills from it:
  // the choices are written at the end, every gap decided.
  const Trial& original = trial;
  // Each candidate's fill of every gap, kept apart, and the gaps cleared
  // again in `into`.
  auto keep_and_clear = [&](Trial& into, const std::vector<std::string>& reason) {
    std::vector<std::vector<double>> kept(gaps.size());
    for (size_t i = 0; i < gaps.size(); ++i)
      if (reason[i].empty()) copy_out(into, gaps[i], &kept[i]);
    for (const Gap& g : gaps) clear_gap(into, g);
    return kept;
  };
  // The PCA fills every gap of a marker at once: run it once, use it per gap.
  // It fills a working copy, since it reads the trial as it writes it.
  std::vector<std::string> pca_reason;
  std::vector<std::vector<double>> pca_xyz;
  {
    Trial work = coordinates_only(trial);
    pca_reason =
        apply_method(Method::Pca, work, work, gaps, opt, stats, {true, nullptr, &pca_progress});
    pca_xyz = keep_and_clear(work, pca_reason);
  }
  if (progress) progress(validation_steps + markers, total, "pca fill of the gaps");
  // So does local (one PCA per marker and segment), which writes its fills
  // once every PCA is done: into the trial itself, and out again. On a long
  // trial the copy's memory goes to local's threads (donor_fill.cpp).
  // Its gap samples are put back bit for bit (a file's missing cells may
  // hold NaNs of either sign).
  std::vector<std::vector<double>> as_read(gaps.size());
  for (size_t i = 0; i < gaps.size(); ++i) copy_out(trial, gaps[i], &as_read[i]);
  const std::vector<std::string> local_reason =
      apply_method(Method::Local, trial, trial, gaps, opt, stats, {true, nullptr, &local_progress});
  std::vector<std::vector<double>> local_xyz(gaps.size());
  for (size_t i = 0; i < gaps.size(); ++i) {
    if (local_reason[i].empty()) copy_out(trial, gaps[i], &local_xyz[i]);
    copy_in(trial, gaps[i], as_read[i]);
  }
  if (progress) progress(validation_steps + 2 * markers, total, "local fill of the gaps");
  // The single candidates' working copy, one gap at a time.
  Trial work = coordinates_only(trial);
  int chosen_markers = 0;
  auto marker_done = [&](size_t i) {
    if (progress && (i + 1 == gaps.size() || gaps[i + 1].marker != gaps[i].marker))
      progress(validation_steps + 2 * markers + ++chosen_markers, total,
               "choice per gap: " + trial.markers[gaps[i].marker]);
  };
  Trial& scratch = work;
  // The chosen fills, written into `trial` once every gap is decided.
  std::vector<std::pair<size_t, std::vector<double>>> chosen;
  const double mm = mm_per_unit(trial.units);
  const double limit = opt.max_expected_error_mm / (mm > 0 ? mm : 1.0);

  FillReport report;
  BodyReachCache reach_cache;
  for (size_t i = 0; i < gaps.size(); ++i) {
    heartbeat();
    const Gap& gap = gaps[i];
    std::vector<Candidate> cs;
    const BodyCheck body = body_check(original, gap, mm, &reach_cache);
    for (Method m : methods) {
      Candidate c;
      c.method = m;
      if (m == Method::Pca || m == Method::Local) {
        c.why = (m == Method::Pca ? pca_reason : local_reason)[i];
        if (c.filled()) c.xyz = (m == Method::Pca ? pca_xyz : local_xyz)[i];
      } else if (m == Method::Blend) {
        c.why = !pca_reason[i].empty()     ? "pca: " + pca_reason[i]
                : !local_reason[i].empty() ? "local: " + local_reason[i]
                                           : "";
        if (c.filled()) {
          const std::vector<double>&p = pca_xyz[i], &l = local_xyz[i];
          c.xyz.resize(p.size());
          for (size_t k = 0; k < p.size(); ++k) c.xyz[k] = blend_average(p[k], l[k]);
        }
      } else {
        c.why = apply_method(m, original, scratch, {gap}, opt, stats, {true})[0];
        if (c.filled()) copy_out(scratch, gap, &c.xyz);
      }
      for (const MethodScore& s : scores[i])
        if (s.method == m) c.score = s;
      if (c.filled() && c.score.simulated > 0) {
        c.expected = c.score.mean_error;
        c.expected_max = c.score.max_error;
        if (m == Method::Linear || m == Method::Spline) {
          const double p = proxy_error(m, original, scratch, gap, opt, stats);
          c.checked_in_gap = std::isfinite(p);
          c.proxied = raise_to_proxy(p, &c.expected, &c.expected_max);
        }
      }
      if (c.filled()) {
        copy_in(scratch, gap, c.xyz);
        c.off_body = leaves_body(body, c.xyz);
        c.excess = range_excess(checks, gap.marker, c.xyz);
        c.segment = segment_excess(original, checks, gap, c.xyz, nullptr, &c.segment_max);
      }
      cs.push_back(std::move(c));
    }
    // The scratch copy's gap back to missing for the next gap's candidates.
    clear_gap(scratch, gap);
    cross_check(cs);
    range_penalty(cs);
    const std::vector<const Candidate*> order = ranked(cs, gap, original.rate);

    GapResult r;
    r.gap = gap;
    r.method = Method::Auto;
    r.expected = scores[i];
    // The report's per-candidate table carries the honest expectations.
    for (MethodScore& s : r.expected)
      for (const Candidate& c : cs)
        if (c.method == s.method && c.estimated()) {
          s.mean_error = c.expected;
          s.max_error = c.expected_max;
        }
    for (MethodScore& s : r.expected)
      for (const Candidate& c : cs)
        if (c.method == s.method && !c.filled()) s.note = "does not fill this gap: " + c.why;
    if (opt.keep_alternatives)
      for (const Candidate& c : cs)
        if (c.filled()) r.alternatives.push_back({c.method, c.xyz, c.expected, c.expected_max});
    bool any_filled = false;
    for (const Candidate& c : cs) any_filled |= c.filled();
    if (order.empty()) {
      r.filled = false;
      if (!any_filled) {
        r.reason = unfilled_reason(cs);
      } else {
        // Candidates filled it, but none can be vouched for.
        const Candidate* held = nullptr;
        bool ranged = false;
        for (const Candidate& c : cs)
          if (c.filled() && (!held || (c.estimated() && !held->estimated()))) held = &c;
        for (const Candidate& c : cs) ranged |= c.filled() && c.estimated() && c.off_body;
        r.reason = std::string() +
                   (ranged ? "every validated candidate's fill leaves the body (farther from the "
                             "other markers than the marker ever was, by half as much again and "
                             "100 mm)"
                           : "no candidate could be validated on this trial (" +
                                 (held->score.note.empty() ? std::string("no simulated gap")
                                                           : held->score.note) +
                                 ")");
        r.held_method = held->method;
        r.held = held->xyz;
        r.expected_mean = held->expected;
        r.expected_max = held->expected_max;
      }
      report.gaps.push_back(std::move(r));
      marker_done(i);
      continue;
    }
    const Candidate& best = *order.front();
    r.decision_why = choice_why(order, mm);
    // The per-candidate table and the alternatives keep each candidate's own
    // expectation; the gap's is the chosen one's, tempered.
    std::tie(r.expected_mean, r.expected_max) = tempered(cs, best);
    if (best.proxied) r.warnings.push_back(proxy_warning(best.expected, mm));
    if (best.segmented && best.segment * mm >= kSegmentWarnMm)
      r.warnings.push_back(segment_raise_warning(best.segment, best.segment, mm));
    if (best.ranged) r.warnings.push_back(range_raise_warning(best.expected, best.excess, mm));
    if (best.score.extrapolated)
      r.warnings.push_back(extrapolation_warning(best.score, gap.length()));
    add_harder_warning(best.score, r.expected_mean * mm, &r.warnings);
    if (std::isfinite(best.disagreement) && best.disagreement >= best.expected &&
        best.disagreement > best.score.mean_error * 1.5 && best.expected * mm > 1.0)
      r.warnings.push_back("the candidates disagree: " + std::string(method_name(best.method)) +
                           "'s fill lies " + mm_text(best.disagreement, mm) +
                           " mm from the others beyond their own errors, more than its "
                           "validation expected (" +
                           mm_text(best.score.mean_error, mm) + " mm)");
    bool over = key(r.expected_mean) > key(limit);
    // A fill that its checks find at odds with the trial (warned_check) must
    // clear kWarnedShare of the limit.
    std::string failed;
    if (!over && key(r.expected_mean) > key(kWarnedShare * limit)) {
      failed = warned_check(best, cs, r, mm);
      over = !failed.empty();
    }
    if (over) {
      r.held_limit_mm = opt.max_expected_error_mm * (failed.empty() ? 1.0 : kWarnedShare);
      r.reason = held_reason(best.method, r.expected_mean * mm, opt.max_expected_error_mm, failed);
    } else if (!best.checked_in_gap && unvouched(best.score, gap.length(), original.rate)) {
      // Held at any estimate: the limit it was held to is 0.
      over = true;
      r.held_limit_mm = 0;
      r.reason = unvouched_reason(best.method, r.expected_mean * mm);
    }
    if (over && accepted(opt, trial, gap)) {
      r.warnings.push_back(accepted_over(r.reason, r.held_limit_mm == 0));
      r.reason.clear();
    } else if (over) {
      r.filled = false;
      r.over_limit = true;
      r.method = Method::Auto;
      r.held_method = best.method;
      r.held = best.xyz;
      report.gaps.push_back(std::move(r));
      marker_done(i);
      continue;
    }
    chosen.push_back({i, best.xyz});
    r.filled = true;
    r.method = best.method;
    report.gaps.push_back(std::move(r));
    marker_done(i);
  }
  for (const auto& [i, xyz] : chosen) copy_in(trial, gaps[i], xyz);
  return report;
}

}  // namespace gapless
