#include "validate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include "gapless/progress.h"
#include "interpolate.h"
#include "methods.h"
#include "parallel.h"
#include "pca_fill.h"
#include "same_math.h"

namespace gapless {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Per marker: at most this many simulated gaps (more real gaps share them).
constexpr int kMaxSimulatedPerMarker = 24;
// The shortest edge gap that gets a second opinion (second_opinion).
constexpr int kSecondOpinionMin = 16;

struct Run {
  int first, last;  // measured frames, inclusive
};

// Runs end where a joined training trial starts (FillOptions::trial_starts),
// so that no simulated gap spans two recordings.
std::vector<Run> measured_runs(const Trial& t, int m, const std::vector<int>& starts) {
  std::vector<Run> runs;
  const int frames = static_cast<int>(t.num_frames());
  auto starts_trial = [&](int f) {
    return std::find(starts.begin(), starts.end(), f) != starts.end();
  };
  for (int f = 0; f < frames;) {
    if (t.missing(f, m)) {
      ++f;
      continue;
    }
    const int a = f;
    do ++f;
    while (f < frames && !t.missing(f, m) && !starts_trial(f));
    runs.push_back({a, f - 1});
  }
  return runs;
}

// Frames whose second difference would span two joined recordings
// (trial_starts): no motion, unknown there.
std::vector<char> across_trials(int frames, const std::vector<int>& trial_starts) {
  std::vector<char> across(frames, 0);
  for (int s : trial_starts) {
    if (s >= 0 && s < frames) across[s] = 1;
    if (s - 1 >= 0 && s - 1 < frames) across[s - 1] = 1;
  }
  return across;
}

// Up to `k` markers whose distance to `m` varies least (DonorStats), among
// `allowed` (all when null); none when `m` has no statistics.
std::vector<int> steadiest(const DonorStats& stats, int m, int markers, size_t k,
                           const std::vector<char>* allowed = nullptr) {
  std::vector<int> near;
  const int row = m < static_cast<int>(stats.row_of.size()) ? stats.row_of[m] : -1;
  if (row < 0) return near;
  std::vector<std::pair<double, int>> by_sd;
  for (int d = 0; d < markers; ++d) {
    const double sd = stats.dist_sd[static_cast<size_t>(row) * stats.markers + d];
    if (d != m && (!allowed || (*allowed)[d]) && std::isfinite(sd)) by_sd.push_back({sd, d});
  }
  std::sort(by_sd.begin(), by_sd.end());
  for (size_t i = 0; i < by_sd.size() && i < k; ++i) near.push_back(by_sd[i].second);
  return near;
}

// Mean acceleration (norm of the second difference) at frame f, 0 < f <
// frames - 1, of those of `markers` measured at f - 1, f and f + 1; false
// when none is.
bool acceleration_at(const Trial& t, int f, const std::vector<int>& markers, double* mean) {
  double a = 0;
  int n = 0;
  for (int d : markers) {
    if (t.missing(f - 1, d) || t.missing(f, d) || t.missing(f + 1, d)) continue;
    double q = 0;
    for (int c = 0; c < 3; ++c) {
      const double v = t.at(f + 1, d, c) - 2 * t.at(f, d, c) + t.at(f - 1, d, c);
      q += v * v;
    }
    a += std::sqrt(q), ++n;
  }
  if (n) *mean = a / n;
  return n > 0;
}

// How hard a stretch of frames is to fill, as the marker's segment moves in
// it: per frame, the mean acceleration (second difference) of the markers
// whose distance to it varies least, averaged over the stretch. A simulated gap
// should be as hard as the real one: a 6-frame gap over a sprinter's foot
// strike is not judged on 6 frames of mid-stance, where every method looks
// ten times better than it is. Comparisons use ratios only (no log): the
// CLI and the wasm build must rank positions alike.
class Activity {
 public:
  Activity(const Trial& t, int m, const DonorStats& stats, const std::vector<int>& trial_starts) {
    const int frames = static_cast<int>(t.num_frames());
    const std::vector<int> near =
        steadiest(stats, m, static_cast<int>(t.num_markers()), kNeighbours);
    sum_.assign(frames + 1, 0.0);
    count_.assign(frames + 1, 0);
    const std::vector<char> across = across_trials(frames, trial_starts);
    for (int f = 0; f < frames; ++f) {
      double a = 0;
      const bool known = f > 0 && f + 1 < frames && !across[f] && acceleration_at(t, f, near, &a);
      sum_[f + 1] = sum_[f] + (known ? a : 0.0);
      count_[f + 1] = count_[f] + known;
    }
  }
  // Mean activity over frames [first, last] (clipped); NaN where unknown.
  double over(int first, int last) const {
    first = std::max(first, 0);
    last = std::min(last, static_cast<int>(sum_.size()) - 2);
    if (last < first) return kNaN;
    const int n = count_[last + 1] - count_[first];
    if (n * 2 < last - first + 1) return kNaN;  // known on under half the frames
    return (sum_[last + 1] - sum_[first]) / n;
  }

 private:
  static constexpr size_t kNeighbours = 3;
  std::vector<double> sum_;
  std::vector<int> count_;
};

// How far apart two activities are (1 = alike); no log, see Activity.
double activity_mismatch(double a, double b) {
  if (!(a > 0) || !(b > 0)) return a == b ? 1.0 : std::numeric_limits<double>::infinity();
  return a > b ? a / b : b / a;
}

// A simulated gap [start, start+length) with a measured frame on each side,
// not touching the other simulated gaps. -1 when none fits. Without a
// `target` activity: a random position. With one: of the allowed starts, at
// most kScan evenly spread from a random offset, the free one whose activity
// is nearest the target (on a short trial a burst of 3 % of its frames is
// found, which a handful of random draws would miss; on a long one the scan
// steps by total / kScan frames).
int pick_position(const std::vector<Run>& runs, int length, std::vector<char>& taken,
                  std::mt19937& rng, const Activity* activity = nullptr, double target = kNaN) {
  constexpr long kScan = 256;
  std::vector<std::pair<int, int>> ranges;  // allowed starts, inclusive
  long total = 0;
  for (const Run& r : runs)
    if (r.last - r.first + 1 >= length + 2) {
      ranges.push_back({r.first + 1, r.last - length});
      total += r.last - length - r.first;
    }
  // The k-th allowed start.
  auto nth = [&](long k) {
    for (auto [a, b] : ranges) {
      if (k <= b - a) return a + static_cast<int>(k);
      k -= b - a + 1;
    }
    return -1;
  };
  auto is_free = [&](int start) {
    for (int f = start - 1; f <= start + length; ++f)
      if (taken[f]) return false;
    return true;
  };
  auto take = [&](int start) {
    for (int f = start - 1; f <= start + length; ++f) taken[f] = 1;
    return start;
  };
  // Not std::uniform_int_distribution: its algorithm differs between
  // libstdc++ and libc++, and the CLI and the wasm build must pick the same
  // simulated gaps. mt19937's raw output is specified exactly; two draws
  // make 64 bits, whose modulo bias for any trial length is < 2^-30.
  auto draw = [&](long n) {
    const std::uint64_t hi = rng();  // two statements: the order is fixed
    const std::uint64_t v = (hi << 32) | rng();
    return static_cast<long>(v % static_cast<std::uint64_t>(n));
  };
  if (total <= 0) return -1;
  if (activity && std::isfinite(target)) {
    const long step = (total + kScan - 1) / kScan;
    int best = -1;
    double best_mismatch = std::numeric_limits<double>::infinity();
    for (long k = draw(step); k < total; k += step) {
      const int start = nth(k);
      const double mismatch = activity_mismatch(activity->over(start - 1, start + length), target);
      if ((best < 0 || mismatch < best_mismatch) && is_free(start))
        best = start, best_mismatch = mismatch;
    }
    if (best >= 0) return take(best);
  }
  for (int attempt = 0; attempt < 32; ++attempt) {
    const int start = nth(draw(total));
    if (is_free(start)) return take(start);
  }
  return -1;
}

double euclid(const Trial& a, const std::vector<double>& truth, int f, int m, size_t i) {
  double e2 = 0;
  for (int ax = 0; ax < 3; ++ax) {
    const double d = a.at(f, m, ax) - truth[i * 3 + ax];
    e2 += d * d;
  }
  return std::sqrt(e2);
}

// FNV-1a: stable across platforms (std::hash is not).
unsigned name_hash(const std::string& name) {
  unsigned h = 2166136261u;
  for (unsigned char c : name) h = (h ^ c) * 16777619u;
  return h;
}

}  // namespace

std::string extrapolation_warning(const MethodScore& s, int gap_length) {
  return "expected error extrapolated from " + std::to_string(s.simulated) +
         " simulated gaps of up to " + std::to_string(s.length) + " frames (the gap has " +
         std::to_string(gap_length) + ")";
}

void add_harder_warning(const MethodScore& s, double expected_mm,
                        std::vector<std::string>* warnings) {
  if (!(s.harder >= kHarderWarn && expected_mm >= kHarderWarnMm)) return;
  char buf[180];
  std::snprintf(buf, sizeof buf,
                "expected error scaled by %.1f: the gap's frames move %s%.1f times harder than "
                "its simulated gaps (mean acceleration of the nearest markers measured in it)",
                s.harder, s.harder >= kHarderCap ? "at least " : "", s.harder);
  warnings->push_back(buf);
}

const std::vector<Method>& auto_candidates() {
  // Blend is scored from the pca and local fills, so it must follow them.
  static const std::vector<Method> c = {Method::Pca,    Method::Local,  Method::Blend,
                                        Method::Spline, Method::Linear, Method::Rigid,
                                        Method::Pattern};
  return c;
}

namespace {

// Simulated gaps of one marker, sorted by start, and the real gap each
// stands for.
struct SimPlan {
  std::vector<Gap> sim;
  std::vector<size_t> owner;  // index into the real gaps
};

// Places the simulated gaps of marker `m`. Each real gap gets gaps of its own
// length; where the marker's measured frames cannot hold that length (capped
// so the marker keeps at least half of its measured frames), it gets gaps as
// long as fit and as many again of half that length, so that the error can
// be followed as the length grows and extrapolated to the real length.
// `measured`: the frames the marker is measured in.
SimPlan plan_simulations(const Trial& trial, int m, const std::vector<Gap>& gaps,
                         const std::vector<size_t>& real, const FillOptions& opt,
                         const DonorStats& stats, int measured) {
  const Activity activity(trial, m, stats, opt.trial_starts);
  const int frames = static_cast<int>(trial.num_frames());
  const std::vector<Run> runs = measured_runs(trial, m, opt.trial_starts);
  int longest = 0;
  for (const Run& r : runs) longest = std::max(longest, r.last - r.first + 1);
  // Seeded by the marker's name, not its index, so positions do not depend
  // on the marker order in the file.
  std::mt19937 rng(opt.seed * 7919u + name_hash(trial.markers[m]));
  // Frames taken by simulated gaps, apart for the edge gaps' (one-sided) and
  // the interior gaps' (two-sided): the two kinds are scored in separate
  // groups, so they may overlap, and the edge gaps do not take the room the
  // interior ones need.
  std::vector<char> taken_edge(frames, 0), taken_inner(frames, 0);
  const int per_gap = real.size() * opt.validation_positions <= kMaxSimulatedPerMarker
                          ? opt.validation_positions
                          : 1;
  SimPlan plan;
  // Longer real gaps first: they are the hardest to place. Edge gaps (at
  // most two per marker) get one simulated gap before all others, below, and
  // their further ones after the interior gaps': an edge gap's simulated
  // gaps are one-sided, so they cannot stand for an interior gap, nor
  // interior ones for it.
  std::vector<size_t> order = real;
  auto edge_gap = [&](size_t i) { return gaps[i].at_start != gaps[i].at_end; };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (edge_gap(a) != edge_gap(b)) return edge_gap(b);
    return gaps[a].length() > gaps[b].length();
  });
  // An edge gap's first simulated gap lies right beside it, on its measured
  // side, and is an edge gap too (one-sided for every method): the frames
  // nearest the trial's end are the situation the real fill faces, which
  // interior gaps elsewhere are not (a runner leaving the volume, the last
  // posture of a trial).
  auto beside = [&](const Gap& real, int length, Gap* g) {
    if (real.at_start == real.at_end) return false;
    const int first = real.at_end ? real.start - length : real.end + 1;
    const int last = first + length - 1;
    const int lo = real.at_end ? first - 1 : first, hi = real.at_end ? last : last + 1;
    if (lo < 0 || hi >= frames) return false;
    for (int s : opt.trial_starts)
      if (lo < s && s <= hi) return false;  // would span two trials
    for (int f = lo; f <= hi; ++f)
      if (trial.missing(f, m) || taken_edge[f]) return false;
    for (int f = lo; f <= hi; ++f) taken_edge[f] = 1;
    g->marker = m;
    g->start = first;
    g->end = last;
    g->at_start = real.at_start;
    g->at_end = real.at_end;
    return true;
  };
  // Places up to `count` simulated gaps of `length` frames for real gap i;
  // returns how many it placed.
  auto place = [&](size_t i, int length, int count, bool try_beside) {
    int placed = 0;
    for (int k = 0; length >= 1 && k < count; ++k) {
      if (!edge_gap(i) && static_cast<int>(plan.sim.size()) >= kMaxSimulatedPerMarker) break;
      Gap edge;
      if (k == 0 && try_beside && beside(gaps[i], length, &edge)) {
        plan.sim.push_back(edge);
        plan.owner.push_back(i);
        ++placed;
        continue;
      }
      // As hard as the real gap: its activity over its frames and borders
      // (each simulated gap is matched on its own length's window).
      const Gap& r = gaps[i];
      const double target = activity.over(r.start - 1, r.end + 1);
      const int start = pick_position(runs, length, edge_gap(i) ? taken_edge : taken_inner, rng,
                                      &activity, target);
      if (start < 0) break;
      Gap g;
      g.marker = m;
      g.start = start;
      g.end = start + length - 1;
      // An edge gap's fill has one measured side: so has each of its
      // simulated gaps, wherever it lies (no method may use the other side).
      if (edge_gap(i)) g.at_start = gaps[i].at_start, g.at_end = gaps[i].at_end;
      plan.sim.push_back(g);
      plan.owner.push_back(i);
      ++placed;
    }
    return placed;
  };
  // An edge gap (at most two per marker) keeps all its positions: its fill
  // has one side to hold on to, and one simulated gap beside it is one draw
  // (4 % of the samples of edge gaps judged on one lay in gaps more than
  // 3x + 2 mm off, against 0.4 % judged on two). Interior gaps share the
  // marker's budget.
  auto positions = [&](size_t i) { return edge_gap(i) ? opt.validation_positions : per_gap; };
  auto cap = [&](size_t i, int share) {
    return std::min({gaps[i].length(), longest - 2, measured / share});
  };
  // First one simulated gap beside each edge gap (a marker missing at both
  // ends shares its measured frames between the two), so that no edge gap is
  // left without an estimate in its own situation.
  int edges = 0;
  for (size_t i : real) edges += edge_gap(i);
  std::vector<char> first_placed(gaps.size(), 0);
  for (size_t i : order)  // shorter where the measured frames leave no room
    for (int l = edge_gap(i) ? cap(i, 2 * edges) : 0; l >= 1 && !first_placed[i]; l /= 2)
      first_placed[i] = place(i, l, 1, true) > 0;
  for (size_t i : order) {
    if (!edge_gap(i) && static_cast<int>(plan.sim.size()) >= kMaxSimulatedPerMarker) continue;
    const int count = positions(i);
    const int length = cap(i, 2);
    if (first_placed[i] && cap(i, 2 * edges) == length)
      place(i, length, count - 1, false);
    else
      place(i, length, count, !first_placed[i]);
    if (length < gaps[i].length() && length >= 8) place(i, length / 2, count, false);
  }
  // A gap longer than its simulated gaps is extrapolated along the growth
  // fitted over their lengths: with one length only there is no growth to fit
  // (a long end gap whose full-length simulated gaps found no room beside the
  // other end's). Half as long again, so that there are two.
  for (size_t i : order) {
    int shortest = 0, longest_placed = 0, at_longest = 0;
    for (size_t k = 0; k < plan.sim.size(); ++k)
      if (plan.owner[k] == i) {
        const int l = plan.sim[k].length();
        shortest = shortest ? std::min(shortest, l) : l;
        if (l > longest_placed) longest_placed = l, at_longest = 0;
        at_longest += l == longest_placed;
      }
    if (shortest == longest_placed && shortest >= 8 && shortest < gaps[i].length())
      place(i, shortest / 2, positions(i), false);
    else if (edge_gap(i) && shortest == longest_placed && at_longest == 1 &&
             shortest == gaps[i].length() && shortest >= kSecondOpinionMin)
      place(i, shortest / 2, positions(i), false);  // see second_opinion
  }
  std::vector<size_t> idx(plan.sim.size());
  for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  std::sort(idx.begin(), idx.end(),
            [&](size_t a, size_t b) { return plan.sim[a].start < plan.sim[b].start; });
  SimPlan sorted;
  for (size_t k : idx) sorted.sim.push_back(plan.sim[k]), sorted.owner.push_back(plan.owner[k]);
  return sorted;
}

int side_of(const Gap& g) { return g.at_start == g.at_end ? 0 : g.at_start ? 1 : 2; }

// One simulated gap's outcome for one method.
struct SimScore {
  int length = 0;
  size_t owner = 0;
  int side = 0;  // 0: both sides measured, 1: open at the start, 2: open at the end
  double mean = kNaN, max = kNaN;  // NaN: the method could not fill it
};

}  // namespace

double error_growth(double fitted, int length, int longest, bool interior) {
  constexpr double kMinGrowth = 0.5, kMaxGrowth = 2.0;
  constexpr double kFarExtrapolation = 4.0, kFarMinGrowth = 1.0;
  double b = std::min(kMaxGrowth, std::max(kMinGrowth, fitted));
  if (interior && length > kFarExtrapolation * longest) b = std::max(b, kFarMinGrowth);
  return b;
}

namespace {

// The expected error of `method` for a real gap of `length` frames from the
// marker's simulated gaps. Simulated gaps of the gap's own length give it
// directly. Otherwise it is extrapolated from the longest shorter ones, with
// the error growing as length^b: b fitted (log-log least squares) over the
// shorter lengths and bounded by error_growth (validate.h).
// `interior`: the real gap has both sides measured (error_growth).
// `slow_from`: kEdgeModelMinSeconds in frames (validate.h).
MethodScore estimate(Method method, size_t gap, int length, const std::vector<SimScore>& sims,
                     bool interior, double slow_from) {
  MethodScore sc;
  sc.method = method;
  auto at_length = [&](int l, bool own_only, double* mean, double* max) {
    int n = 0;
    double sum = 0, worst = 0;
    for (const SimScore& s : sims)
      if (s.length == l && std::isfinite(s.mean) && (!own_only || s.owner == gap))
        sum += s.mean, worst = std::max(worst, s.max), ++n;
    if (n) *mean = sum / n, *max = worst;
    return n;
  };
  double mean = 0, max = 0;
  if (int n = at_length(length, true, &mean, &max)) {
    sc.mean_error = mean, sc.max_error = max, sc.simulated = n, sc.length = length;
    return sc;
  }
  if (int n = at_length(length, false, &mean, &max)) {  // another gap of the same length
    sc.mean_error = mean, sc.max_error = max, sc.simulated = n, sc.length = length;
    return sc;
  }
  std::vector<int> shorter, longer;
  for (const SimScore& s : sims) {
    if (!std::isfinite(s.mean)) continue;
    std::vector<int>& into = s.length < length ? shorter : longer;
    if (std::find(into.begin(), into.end(), s.length) == into.end()) into.push_back(s.length);
  }
  if (shorter.empty()) {
    if (longer.empty()) {
      sc.note = "could not fill any of its " + std::to_string(sims.size()) + " simulated gaps";
      return sc;
    }
    // Only longer simulated gaps: their error, not scaled down.
    const int l = *std::min_element(longer.begin(), longer.end());
    sc.simulated = at_length(l, false, &mean, &max);
    sc.mean_error = mean, sc.max_error = max, sc.length = l;
    return sc;
  }
  // Every shorter simulated gap is a point (log length, log error): b is
  // their least-squares slope (clamped), and the level is fitted through all
  // of them with that slope, so no single simulated gap decides.
  // A simulated gap filled exactly but for rounding (1e-14) would be a point
  // far down the log scale whose level rounding decides: errors count from
  // kFloorShare of the largest one.
  constexpr double kFloorShare = 1e-6;
  double largest = 0;
  for (const SimScore& s : sims)
    if (std::isfinite(s.mean) && s.length < length) largest = std::max(largest, s.mean);
  const double floor = kFloorShare * largest;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, ratio = 1.0;
  int n = 0, longest = 0;
  for (const SimScore& s : sims) {
    if (!std::isfinite(s.mean) || s.length >= length || !(s.mean > floor)) continue;
    const double lx = same_log(static_cast<double>(s.length)), ly = same_log(s.mean);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly, ++n;
    ratio = std::max(ratio, s.max / s.mean);
    longest = std::max(longest, s.length);
  }
  if (n == 0) {  // shorter gaps filled exactly (zero error): nothing to scale
    const int l = *std::max_element(shorter.begin(), shorter.end());
    sc.simulated = at_length(l, false, &mean, &max);
    sc.mean_error = mean, sc.max_error = max, sc.length = l;
    sc.extrapolated = true;
    return sc;
  }
  double b = 1.0;
  const double den = n * sxx - sx * sx;
  if (n >= 2 && den > 1e-12) b = (n * sxy - sx * sy) / den;
  b = error_growth(b, length, longest, interior);
  const double level = (sy - b * sx) / n;
  double at = level + b * same_log(static_cast<double>(length));
  // An edge gap's model fill (pca, local, blend) past kEdgeModelKnee times
  // its longest simulated gap, where that one spans kEdgeModelMinSeconds or
  // more: the error grows on at kEdgeModelFarGrowth at most (validate.h).
  const bool model = method == Method::Pca || method == Method::Local || method == Method::Blend;
  if (model && !interior && longest >= slow_from && length > kEdgeModelKnee * longest) {
    const double knee = same_log(kEdgeModelKnee * longest);
    at = level + b * knee +
         std::min(b, kEdgeModelFarGrowth) * (same_log(static_cast<double>(length)) - knee);
  }
  sc.mean_error = same_exp(at);
  sc.max_error = sc.mean_error * ratio;
  sc.simulated = n;
  sc.length = longest;
  sc.extrapolated = true;
  return sc;
}

// An edge gap judged on a single simulated gap of its own length (no room
// for a second) rests on one draw: on accuracy section 3 (seeds 1-2), 7 % of
// the filled samples of such gaps over 200 frames lay in gaps more than
// 3x + 2 mm off, against 0.5 % on two. When it also has shorter simulated
// gaps of its own (placed where its measured frames left no room for its
// length, as for a marker missing at both ends, or by plan_simulations for
// this, half its length, for a gap of kSecondOpinionMin frames or more), its
// expected error is the geometric mean of that one draw and the error
// extrapolated from the shorter ones: a second opinion that moves the
// estimate halfway (in log) towards it, either way. Where either is 0 (a
// fill exact but for rounding) the draw stands alone.
MethodScore second_opinion(Method method, size_t gap, int length, const std::vector<SimScore>& sims,
                           MethodScore direct, double slow_from) {
  if (direct.simulated != 1 || direct.extrapolated || direct.length != length) return direct;
  int own = 0;
  std::vector<SimScore> shorter_own;
  for (const SimScore& s : sims) {
    if (s.owner != gap || !std::isfinite(s.mean)) continue;
    own += s.length == length;
    if (s.length < length) shorter_own.push_back(s);
  }
  if (own != 1 || shorter_own.empty()) return direct;
  const MethodScore shorter = estimate(method, gap, length, shorter_own, false, slow_from);
  if (shorter.simulated == 0 || !(shorter.mean_error > 0) || !(direct.mean_error > 0))
    return direct;
  direct.mean_error = std::sqrt(direct.mean_error * shorter.mean_error);
  direct.max_error = std::max(direct.max_error, shorter.max_error);
  direct.shorter = shorter.simulated;
  direct.shorter_length = shorter.length;
  return direct;
}

// The estimate of a real gap rests on the simulated gaps in its situation
// (both sides measured, or open on the same side as it), since an edge gap's
// fill has only one side to hold on to; on the others only where none of
// those could be filled (an interior gap judged on edge gaps is judged
// harder, never easier, than it is).
// `rate`: the trial's frames per second (0 if unknown), for the edge gaps'
// slower growth of a model fill's error (estimate).
MethodScore estimate_for(Method method, size_t gap, const Gap& real,
                         const std::vector<SimScore>& sims, double rate) {
  std::vector<SimScore> same;
  for (const SimScore& s : sims)
    if (s.side == side_of(real)) same.push_back(s);
  const bool interior = side_of(real) == 0;
  // (in double: a rate of any size, no overflowing cast)
  const double slow_from = rate > 0 ? kEdgeModelMinSeconds * rate : kEdgeModelMinFrames;
  MethodScore sc = estimate(method, gap, real.length(), same, interior, slow_from);
  if (!interior) return second_opinion(method, gap, real.length(), same, sc, slow_from);
  if (sc.simulated > 0 || same.size() == sims.size()) return sc;
  return estimate(method, gap, real.length(), sims, interior, slow_from);
}

}  // namespace

namespace {

// The donors each real gap of marker `m` really has (measured throughout it
// and at its measured ends), per real gap: 1 = a donor.
std::map<size_t, std::vector<char>> real_donors(const Trial& trial, const std::vector<Gap>& gaps,
                                                const std::vector<size_t>& real) {
  const int frames = static_cast<int>(trial.num_frames());
  const int num_markers = static_cast<int>(trial.num_markers());
  std::map<size_t, std::vector<char>> donors;
  for (size_t i : real) {
    const int first = std::max(0, gaps[i].start - 1), last = std::min(frames - 1, gaps[i].end + 1);
    std::vector<char>& ok = donors[i];
    ok.assign(num_markers, 1);
    for (int d = 0; d < num_markers; ++d)
      for (int f = first; f <= last && ok[d]; ++f) ok[d] = !trial.missing(f, d);
  }
  return donors;
}

// The real fill learns from every measured frame of the marker, so each
// simulated gap must be filled from nearly as many: punching them all at once
// would leave a short trial's marker a fraction of its frames (a marker
// measured in 210 frames, with simulated gaps of 105 and 52 frames, kept 53)
// and make every model method look far worse than it is. Simulated gaps are
// scored in groups that each take at most this share of the marker's measured
// frames (a longer simulated gap is a group of its own).
constexpr double kGroupShare = 0.1;

// Interior and edge gaps' simulated gaps may overlap (see plan_simulations):
// a group holds one kind only.
std::vector<std::vector<size_t>> sim_groups(const std::vector<Gap>& sim, int measured) {
  const double budget = kGroupShare * measured;
  std::vector<std::vector<size_t>> groups;
  for (bool edge : {false, true}) {
    double used = 0;
    bool open = false;
    for (size_t k = 0; k < sim.size(); ++k) {
      if ((sim[k].at_start != sim[k].at_end) != edge) continue;
      if (!open || used + sim[k].length() > budget) groups.emplace_back(), used = 0, open = true;
      groups.back().push_back(k);
      used += sim[k].length();
    }
  }
  return groups;
}

// The simulated gaps of one marker in the working copy `w`: scores each
// candidate on them, group by group, leaving `w` as the trial after each.
class MarkerSims {
 public:
  MarkerSims(const Trial& trial, Trial& w, int m, const std::vector<Gap>& gaps,
             const std::vector<size_t>& real, const SimPlan& plan,
             const std::map<size_t, std::vector<char>>& donors, const FillOptions& opt,
             const DonorStats& stats, bool pca_blended, int measured)
      : trial_(trial),
        w_(w),
        m_(m),
        gaps_(gaps),
        real_(real),
        sim_(plan.sim),
        owner_(plan.owner),
        opt_(opt),
        stats_(stats),
        pca_blended_(pca_blended),
        donors_(donors) {
    for (const Gap& g : sim_)
      for (int f = g.start; f <= g.end; ++f)
        for (int a = 0; a < 3; ++a) truth_.push_back(trial.at(f, m, a));
    // `measured`: the marker's measured frames in the whole trial (`trial`
    // may be a thinned copy of it), so that a thinned copy groups alike.
    groups_ = sim_groups(sim_, measured);
    offset_.assign(sim_.size(), 0);
    for (size_t k = 1; k < sim_.size(); ++k) offset_[k] = offset_[k - 1] + sim_[k - 1].length();
  }

  // Fills the simulated gaps with `method` and scores them against the truth.
  // pca, local and blend fill a group's gaps at once (blend from the kept pca
  // and local fills, which is why candidates list it after them).
  std::vector<SimScore> score(Method method) {
    std::vector<SimScore> result(sim_.size());
    const bool keep = method == Method::Pca || method == Method::Local;
    if (keep) kept_[method].assign(truth_.size(), kNaN);
    for (const std::vector<size_t>& group : groups_) {
      heartbeat();
      punch(group);
      if (method == Method::Blend || method == Method::Pca || method == Method::Local) {
        fill_group(method, group);
        for (size_t k : group) result[k] = score_sim(k, keep ? &kept_[method] : nullptr);
      } else {
        // One simulated gap at a time, each cleared before the next is filled.
        for (size_t k : group) {
          heartbeat();
          apply_method(method, w_, w_, {sim_[k]}, opt_, stats_,
                       {pca_blended_, &donors_.at(owner_[k])});
          result[k] = score_sim(k, nullptr);
          set_missing(sim_[k]);
        }
      }
      restore(group);
    }
    return result;
  }

 private:
  void set_missing(const Gap& g) {
    for (int f = g.start; f <= g.end; ++f)
      for (int a = 0; a < 3; ++a) w_.at(f, m_, a) = kNaN;
  }
  // A simulated gap keeps its real gap's situation: the markers missing
  // during the real gap are missing during the simulated one too, so every
  // method, the PCA included, has only the donors the real gap has.
  void punch(const std::vector<size_t>& group) {
    const int num_markers = static_cast<int>(trial_.num_markers());
    for (size_t k : group) {
      set_missing(sim_[k]);
      const std::vector<char>& ok = donors_.at(owner_[k]);
      for (int d = 0; d < num_markers; ++d)
        if (d != m_ && !ok[d])
          for (int f = sim_[k].start; f <= sim_[k].end; ++f)
            for (int a = 0; a < 3; ++a) w_.at(f, d, a) = kNaN;
    }
  }
  // Puts the working copy back as the trial: the marker's real gaps (which
  // the model fills fill too) and the group's frames of every marker.
  void restore(const std::vector<size_t>& group) {
    const int num_markers = static_cast<int>(trial_.num_markers());
    for (size_t i : real_)  // as read, bit for bit (a copy serves markers in any order)
      for (int f = gaps_[i].start; f <= gaps_[i].end; ++f)
        for (int a = 0; a < 3; ++a) w_.at(f, m_, a) = trial_.at(f, m_, a);
    for (size_t k : group)
      for (int f = sim_[k].start; f <= sim_[k].end; ++f)
        for (int d = 0; d < num_markers; ++d)
          for (int a = 0; a < 3; ++a) w_.at(f, d, a) = trial_.at(f, d, a);
  }

  void fill_group(Method method, const std::vector<size_t>& group) {
    if (method == Method::Blend) {
      const auto p = kept_.find(Method::Pca), l = kept_.find(Method::Local);
      if (p == kept_.end() || l == kept_.end()) return;
      for (size_t k : group)
        for (int f = sim_[k].start; f <= sim_[k].end; ++f) {
          const size_t i = offset_[k] + (f - sim_[k].start);
          for (int a = 0; a < 3; ++a)
            w_.at(f, m_, a) = blend_average(p->second[i * 3 + a], l->second[i * 3 + a]);
        }
    } else if (method == Method::Pca) {
      // Every gap of the marker at once (the group's and the real ones), as
      // the real fill runs it.
      std::vector<Gap> all;
      for (size_t k : group) all.push_back(sim_[k]);
      for (size_t i : real_) all.push_back(gaps_[i]);
      std::sort(all.begin(), all.end(),
                [](const Gap& a, const Gap& b) { return a.start < b.start; });
      apply_method(method, w_, w_, all, opt_, stats_, {pca_blended_});
    } else if (method == Method::Local) {
      std::vector<Gap> sims;
      std::vector<const std::vector<char>*> allowed;
      for (size_t k : group) sims.push_back(sim_[k]), allowed.push_back(&donors_.at(owner_[k]));
      const std::vector<std::string> why = fill_local(w_, w_, sims, opt_, stats_, allowed);
      if (opt_.blend)
        for (size_t j = 0; j < sims.size(); ++j)
          if (why[j].empty()) blend_borders(w_, w_, sims[j], blend_bounds(sims, j, opt_.trial_starts));
    }
  }

  SimScore score_sim(size_t k, std::vector<double>* keep) {
    const Gap& g = sim_[k];
    SimScore r;
    r.length = g.length();
    r.owner = owner_[k];
    r.side = side_of(g);
    double sum = 0, mx = 0;
    bool ok = true;
    for (int f = g.start; f <= g.end; ++f) {
      const size_t i = offset_[k] + (f - g.start);
      const double e = euclid(w_, truth_, f, m_, i);
      if (keep)
        for (int a = 0; a < 3; ++a) (*keep)[i * 3 + a] = w_.at(f, m_, a);
      ok = ok && std::isfinite(e);
      sum += e, mx = std::max(mx, e);
    }
    if (ok) r.mean = sum / g.length(), r.max = mx;
    return r;
  }

  const Trial& trial_;
  Trial& w_;
  const int m_;
  const std::vector<Gap>& gaps_;
  const std::vector<size_t>& real_;
  const std::vector<Gap>& sim_;
  const std::vector<size_t>& owner_;
  const FillOptions& opt_;
  const DonorStats& stats_;
  const bool pca_blended_;
  const std::map<size_t, std::vector<char>>& donors_;
  std::vector<double> truth_;
  std::vector<std::vector<size_t>> groups_;
  std::vector<size_t> offset_;
  std::map<Method, std::vector<double>> kept_;  // pca and local fills, laid out as truth_
};

// How much harder each real gap of marker `m` is than the simulated gaps
// that stand for it (1 = as hard, or unknown): the mean acceleration of the
// steadiest markers measured throughout the real gap (its donors), over the
// real gap's frames against over its simulated gaps' frames. The positions
// are chosen as hard as the real gap (Activity), but on its steadiest
// neighbours, which may be missing in the real gap, and the real gap may be
// the hardest stretch of the trial (a burst at a trial's start, judged beside
// it on a still posture): the estimate is then scaled up by the ratio.
std::map<size_t, double> harder_than_simulated(const Trial& trial, int m,
                                               const std::vector<Gap>& gaps,
                                               const std::vector<size_t>& real, const SimPlan& plan,
                                               const std::map<size_t, std::vector<char>>& donors,
                                               const DonorStats& stats,
                                               const std::vector<int>& trial_starts) {
  constexpr size_t kNeighbours = 3;
  std::map<size_t, double> ratio;
  const int frames = static_cast<int>(trial.num_frames());
  const std::vector<char> across = across_trials(frames, trial_starts);
  for (size_t i : real) {
    ratio[i] = 1.0;
    const std::vector<int> near =
        steadiest(stats, m, static_cast<int>(trial.num_markers()), kNeighbours, &donors.at(i));
    if (near.empty()) continue;
    // Mean over [first, last] of the per-frame mean acceleration; NaN where
    // known on under half the frames.
    auto activity = [&](int first, int last) {
      first = std::max(first, 1), last = std::min(last, frames - 2);
      double sum = 0;
      int known = 0;
      for (int f = first; f <= last; ++f) {
        double a = 0;
        if (!across[f] && acceleration_at(trial, f, near, &a)) sum += a, ++known;
      }
      return known * 2 >= last - first + 1 && known > 0 ? sum / known : kNaN;
    };
    const double at_real = activity(gaps[i].start - 1, gaps[i].end + 1);
    double sum = 0;
    int n = 0;
    for (size_t k = 0; k < plan.sim.size(); ++k)
      if (plan.owner[k] == i) {
        const double a = activity(plan.sim[k].start - 1, plan.sim[k].end + 1);
        if (std::isfinite(a)) sum += a, ++n;
      }
    if (n == 0 || !(at_real > 0) || !(sum > 0)) continue;
    ratio[i] = std::min(kHarderCap, std::max(1.0, at_real / (sum / n)));
  }
  return ratio;
}

// A long trial's simulated gaps are scored by the model methods (pca, local
// and blend) on a thinned copy of it: every frame of each simulated gap and
// its two border frames, the first frame and the borders of each of the
// marker's real gaps (which the model fills fill too), one missing frame of
// each marker that has any (so that the same markers count as measured in
// every frame, which the PCA centres on), and every k-th other frame, k the
// smallest that leaves at most FillOptions::validation_frames of those (so
// between half and all of that many). The models then learn from every k-th
// frame of the trial, the simulated gaps keep all their frames and borders,
// and the estimate costs a k-th; the real fill always learns from every
// frame. Trials of at most FillOptions::validation_frames frames are scored
// whole.

struct Thinned {
  Trial original, work;
  // Every gap as given, marker m's real gaps remapped to the copy's frames
  // (the others are not used on the copy).
  std::vector<Gap> gaps;
  std::vector<size_t> real;  // marker m's real gaps (each keeps a frame in the copy)
  SimPlan plan;
  // trial_starts remapped to the copy's frames. Only spline reads them, and
  // it scores on the whole trial; remapped so that no later reader is misled.
  FillOptions opt;
};

// `first_missing`: per marker, its first missing frame (-1 if none).
Thinned thin(const Trial& trial, const std::vector<Gap>& gaps, const std::vector<size_t>& real,
             const SimPlan& plan, const FillOptions& opt, const std::vector<int>& first_missing) {
  const int frames = static_cast<int>(trial.num_frames());
  const int most = std::max(1, opt.validation_frames);
  const int stride = (frames + most - 1) / most;
  std::vector<char> keep(frames, 0);
  for (int f = 0; f < frames; f += stride) keep[f] = 1;
  // Each simulated gap with two frames on either side: pca's border blend
  // (blend_borders) reads the marker's measured step beyond its border.
  for (const Gap& g : plan.sim)
    for (int f = std::max(0, g.start - 2); f <= std::min(frames - 1, g.end + 2); ++f) keep[f] = 1;
  for (size_t i : real)
    for (int f : {gaps[i].start - 1, gaps[i].start, gaps[i].end + 1})
      if (f >= 0 && f < frames) keep[f] = 1;
  for (int f : first_missing)
    if (f >= 0) keep[f] = 1;
  std::vector<int> before(frames + 1, 0);  // kept frames before f
  for (int f = 0; f < frames; ++f) before[f + 1] = before[f] + keep[f];
  Thinned th;
  const size_t row = trial.num_markers() * 3;
  th.original.markers = trial.markers;
  th.original.units = trial.units;
  th.original.rate = trial.rate;
  th.original.xyz.reserve(static_cast<size_t>(before[frames]) * row);
  for (int f = 0; f < frames; ++f)
    if (keep[f])
      th.original.xyz.insert(th.original.xyz.end(), trial.xyz.begin() + f * row,
                             trial.xyz.begin() + (f + 1) * row);
  th.work = th.original;
  auto remap = [&](Gap g) {
    const int first = before[g.start], last = before[g.end + 1] - 1;
    g.start = first, g.end = last;
    return g;
  };
  th.gaps = gaps;
  for (size_t i : real) {
    th.gaps[i] = remap(gaps[i]);
    if (th.gaps[i].start <= th.gaps[i].end) th.real.push_back(i);
  }
  th.plan.owner = plan.owner;
  for (const Gap& g : plan.sim) th.plan.sim.push_back(remap(g));
  th.opt = opt;
  for (int& s : th.opt.trial_starts) s = before[std::min(std::max(s, 0), frames)];
  return th;
}

}  // namespace

std::vector<std::vector<MethodScore>> self_validate(const Trial& trial,
                                                    const std::vector<Gap>& gaps,
                                                    const std::vector<Method>& candidates,
                                                    const FillOptions& opt, const DonorStats& stats,
                                                    bool pca_blended, const ProgressFn& progress) {
  std::vector<int> markers;
  for (const Gap& g : gaps)
    if (markers.empty() || markers.back() != g.marker) markers.push_back(g.marker);
  const int frames = static_cast<int>(trial.num_frames());
  auto is_model = [](Method method) {
    return method == Method::Pca || method == Method::Local || method == Method::Blend;
  };
  const bool thinned =
      frames > opt.validation_frames && std::any_of(candidates.begin(), candidates.end(), is_model);
  // Some candidate scores on the whole trial (a light working copy of it:
  // the fills need only the coordinates).
  const bool whole = !thinned || !std::all_of(candidates.begin(), candidates.end(), is_model);
  std::vector<int> first_missing(trial.num_markers(), -1);
  if (thinned)
    for (size_t d = 0; d < trial.num_markers(); ++d)
      for (int f = 0; f < frames && first_missing[d] < 0; ++f)
        if (trial.missing(f, d)) first_missing[d] = f;
  // The markers are validated independently (parallel.h), each on its own
  // working copies: a thinned copy per marker for the model candidates of a
  // long trial, and a whole-trial copy per thread for the others, which a
  // marker leaves as it found it. Where the other threads' copies would
  // cost more than FillOptions::thread_copy_bytes together, one copy serves
  // every marker, in order, after the rest.
  const int threads = usable_threads(opt.threads);
  FillOptions one = opt;  // what a marker's fills run with: it is one piece
  one.threads = 1;
  const bool copy_per_thread =
      threads > 1 &&
      static_cast<size_t>(threads - 1) * trial.xyz.size() * sizeof(double) <= opt.thread_copy_bytes;
  const int copies = whole ? (copy_per_thread ? threads : 1) : 0;
  std::vector<Trial> work(copies);  // each made when its thread first needs it
  // Per marker: its real gaps (indices into gaps), and per candidate their
  // scores; what the whole-trial pass needs if it comes after.
  struct PerMarker {
    std::vector<size_t> real;
    std::vector<std::vector<MethodScore>> by_candidate;
    SimPlan plan;
    std::map<size_t, std::vector<char>> donors;
    std::map<size_t, double> harder;
    int measured = 0;
    bool deferred = false;
    int steps = 0;     // candidates scored
    std::string what;  // the last one's name
  };
  std::vector<PerMarker> per(markers.size());
  const int num_candidates = static_cast<int>(candidates.size());
  // Progress in steps of one marker and candidate: reported as they go for
  // the markers the calling thread validates (slot 0), and for the others'
  // once they are done. A marker's steps so far are its scored candidates.
  int done = 0;
  const int total = static_cast<int>(markers.size()) * num_candidates;
  std::vector<int> steps_done(markers.size(), 0);
  auto report_marker = [&](int k) {
    const PerMarker& pm = per[k];
    if (pm.steps == steps_done[k]) return;
    done += pm.steps - steps_done[k];
    steps_done[k] = pm.steps;
    if (progress) progress(done, total, trial.markers[markers[k]] + " (" + pm.what + ")");
  };
  auto score_into = [&](int k, int slot, size_t c, const std::vector<SimScore>& result) {
    PerMarker& pm = per[k];
    for (size_t j = 0; j < pm.real.size(); ++j) {
      const size_t i = pm.real[j];
      MethodScore sc = estimate_for(candidates[c], i, gaps[i], result, trial.rate);
      if (sc.simulated > 0) {
        sc.harder = pm.harder.at(i);
        sc.mean_error *= sc.harder, sc.max_error *= sc.harder;
      }
      pm.by_candidate[c][j] = sc;
    }
    ++pm.steps;
    pm.what = method_name(candidates[c]);
    if (slot == 0) report_marker(k);
  };
  auto whole_copy = [&](int slot) -> Trial& {
    if (work[slot].xyz.empty()) work[slot] = coordinates_only(trial);
    return work[slot];
  };
  // Scores the candidates of marker k that run on the whole trial.
  auto score_whole = [&](int k, int slot) {
    PerMarker& pm = per[k];
    MarkerSims sims(trial, whole_copy(slot), markers[k], gaps, pm.real, pm.plan, pm.donors, one,
                    stats, pca_blended, pm.measured);
    for (size_t c = 0; c < candidates.size(); ++c)
      if (!(thinned && is_model(candidates[c]))) score_into(k, slot, c, sims.score(candidates[c]));
  };
  auto validate_marker = [&](int k, int slot) {
    PerMarker& pm = per[k];
    const int m = markers[k];
    heartbeat();
    for (size_t i = 0; i < gaps.size(); ++i)
      if (gaps[i].marker == m) pm.real.push_back(i);
    pm.by_candidate.assign(candidates.size(), std::vector<MethodScore>(pm.real.size()));
    for (int f = 0; f < frames; ++f) pm.measured += !trial.missing(f, m);
    pm.plan = plan_simulations(trial, m, gaps, pm.real, opt, stats, pm.measured);
    heartbeat();
    if (pm.plan.sim.empty()) {
      for (size_t c = 0; c < candidates.size(); ++c)
        for (MethodScore& sc : pm.by_candidate[c]) {
          sc.method = candidates[c];
          sc.note =
              "no room for a simulated gap (the marker is measured for at most 2 frames in a row)";
        }
      pm.steps = num_candidates, pm.what = method_name(candidates.back());
      if (slot == 0) report_marker(k);
      return;
    }
    pm.donors = real_donors(trial, gaps, pm.real);
    pm.harder =
        harder_than_simulated(trial, m, gaps, pm.real, pm.plan, pm.donors, stats, opt.trial_starts);
    heartbeat();
    if (thinned) {
      Thinned th = thin(trial, gaps, pm.real, pm.plan, one, first_missing);
      heartbeat();
      MarkerSims model(th.original, th.work, m, th.gaps, th.real, th.plan, pm.donors, th.opt,
                       stats, pca_blended, pm.measured);
      for (size_t c = 0; c < candidates.size(); ++c)
        if (is_model(candidates[c])) score_into(k, slot, c, model.score(candidates[c]));
    }
    if (!whole) return;
    if (copies > 1 || threads == 1)
      score_whole(k, slot);
    else
      pm.deferred = true;
  };
  parallel_for(static_cast<int>(markers.size()), threads, validate_marker, report_marker);
  for (size_t k = 0; k < markers.size(); ++k)
    if (per[k].deferred) score_whole(static_cast<int>(k), 0);
  std::vector<std::vector<MethodScore>> scores(gaps.size());
  for (PerMarker& pm : per)
    for (size_t j = 0; j < pm.real.size(); ++j)
      for (size_t c = 0; c < candidates.size(); ++c)
        scores[pm.real[j]].push_back(std::move(pm.by_candidate[c][j]));
  return scores;
}

}  // namespace gapless
