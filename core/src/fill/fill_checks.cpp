#include "fill_checks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>

#include "cold.h"
#include "format_number.h"
#include "gapless/progress.h"
#include "gapless/report.h"
#include "methods.h"
#include "validate.h"

namespace gapless {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double distance(const Trial& t, int f, int a, int b) {
  double e2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double v = t.at(f, a, k) - t.at(f, b, k);
    e2 += v * v;
  }
  return std::sqrt(e2);
}

// Markers on the gapped marker's segment: the relative SD of their distance
// to it is under kRigidShare where both are measured (on at least
// kRigidSamples sampled frames).
constexpr double kRigidShare = 0.05;
constexpr int kRigidSamples = 20;

std::vector<RigidNeighbour> rigid_neighbours(const Trial& t, int m) {
  const int frames = static_cast<int>(t.num_frames()), markers = static_cast<int>(t.num_markers());
  const int stride = std::max(1, frames / 4000);
  std::vector<RigidNeighbour> out;
  for (int d = 0; d < markers; ++d) {
    if (d == m) continue;
    double sum = 0, sum2 = 0, lo = kNaN, hi = kNaN;
    int n = 0;
    for (int f = 0; f < frames; f += stride) {
      if (t.missing(f, m) || t.missing(f, d)) continue;
      const double x = distance(t, f, m, d);
      sum += x, sum2 += x * x, ++n;
      if (!(x >= lo)) lo = x;
      if (!(x <= hi)) hi = x;
    }
    if (n < kRigidSamples) continue;
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    if (mean > 0 && sd < kRigidShare * mean) out.push_back({d, mean, sd, lo, hi});
  }
  // Most rigid first (ties: the lower index), by insertion: a few dozen
  // at most, and a total order, so the same as any sort (and less code in
  // the wasm module than std::sort's).
  auto before = [](const RigidNeighbour& a, const RigidNeighbour& b) {
    return a.sd / a.mean < b.sd / b.mean || (a.sd / a.mean == b.sd / b.mean && a.marker < b.marker);
  };
  for (size_t i = 1; i < out.size(); ++i)
    for (size_t j = i; j > 0 && before(out[j], out[j - 1]); --j) std::swap(out[j], out[j - 1]);
  if (out.size() > static_cast<size_t>(kRigidNeighbours)) out.resize(kRigidNeighbours);
  // The range over every frame both are measured in, not the sample: the
  // segment floor (segment_excess) must not count as excess what the
  // unsampled frames measured.
  if (stride > 1)
    for (RigidNeighbour& n : out)
      for (int f = 0; f < frames; ++f) {
        if (t.missing(f, m) || t.missing(f, n.marker)) continue;
        const double x = distance(t, f, m, n.marker);
        n.lo = std::min(n.lo, x), n.hi = std::max(n.hi, x);
      }
  return out;
}

std::string mm_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 10 ? "%.1f" : "%.0f", v);
  return buf;
}
}  // namespace

FillChecks fill_checks(const Trial& t, const std::vector<int>& gapped) {
  const int frames = static_cast<int>(t.num_frames()), markers = static_cast<int>(t.num_markers());
  FillChecks c;
  c.typical_step.assign(markers, kNaN);
  c.lo.assign(markers * 3, kNaN);
  c.hi.assign(markers * 3, kNaN);
  c.rigid.assign(markers, {});
  const int stride = std::max(1, frames / 20000);
  for (int m : gapped) {
    heartbeat();
    std::vector<double> steps;
    for (int f = 1; f < frames; f += stride) {
      if (t.missing(f, m) || t.missing(f - 1, m)) continue;
      double e2 = 0;
      for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, m, a) - t.at(f - 1, m, a), 2);
      steps.push_back(std::sqrt(e2));
    }
    c.rigid[m] = rigid_neighbours(t, m);
    if (!steps.empty()) {
      std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
      c.typical_step[m] = steps[steps.size() / 2];
    }
    for (int f = 0; f < frames; ++f) {
      if (t.missing(f, m)) continue;
      for (int a = 0; a < 3; ++a) {
        const double v = t.at(f, m, a);
        double& lo = c.lo[m * 3 + a];
        double& hi = c.hi[m * 3 + a];
        if (!(v >= lo)) lo = v;
        if (!(v <= hi)) hi = v;
      }
    }
  }
  return c;
}

namespace {

// Marker m's position in the frame of markers a, b, c at frame f (origin a,
// first axis towards b, second in the plane of c); false where one of them
// is missing or c lies within about 15 degrees of the line ab (the frame's
// turn about that line would be noise).
bool local_position(const Trial& t, int f, int m, const int* abc, double p[3]) {
  if (t.missing(f, m) || t.missing(f, abc[0]) || t.missing(f, abc[1]) || t.missing(f, abc[2]))
    return false;
  double u[3], v[3], d[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = t.at(f, abc[1], k) - t.at(f, abc[0], k);
    v[k] = t.at(f, abc[2], k) - t.at(f, abc[0], k);
    d[k] = t.at(f, m, k) - t.at(f, abc[0], k);
  }
  const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const double nv0 = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(nu > 0) || !(nv0 > 0)) return false;
  for (double& x : u) x /= nu;
  const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  for (int k = 0; k < 3; ++k) v[k] -= uv * u[k];
  const double nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(nv > 0.25 * nv0)) return false;
  for (double& x : v) x /= nv;
  const double w[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                       u[0] * v[1] - u[1] * v[0]};
  p[0] = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
  p[1] = d[0] * v[0] + d[1] * v[1] + d[2] * v[2];
  p[2] = d[0] * w[0] + d[1] * w[1] + d[2] * w[2];
  return true;
}

double quantile_of(std::vector<double>& v, double q) {
  const size_t at = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + at, v.end());
  return v[at];
}

// The neighbours judged by: those whose distance to the marker changes least
// over W frames (the 90th percentile over the trial: a marker on another
// segment changes it whenever the joint moves, and one relocation changes it
// in a few of those pairs only).
// Distances, not a position in the neighbours' frame: three markers on a
// segment are often nearly in line (a thigh's), and such a frame turns with
// their noise.
constexpr double kJudgeQuantile = 0.9;
constexpr int kJudges = 3;

// Three values per frame (or none, where row(f, out) is false) as prefix
// sums: their mean over any frames [from, to] in O(1).
struct PrefixMeans {
  std::vector<double> sum;  // per frame + 1: the three sums, then the count
  template <class Row>
  void build(int frames, const Row& row) {
    sum.assign(4 * (static_cast<size_t>(frames) + 1), 0.0);
    for (int f = 0; f < frames; ++f) {
      double v[3];
      const bool ok = row(f, v);
      for (int a = 0; a < 3; ++a) sum[4 * (f + 1) + a] = sum[4 * f + a] + (ok ? v[a] : 0.0);
      sum[4 * (f + 1) + 3] = sum[4 * f + 3] + (ok ? 1 : 0);
    }
  }
  // False outside [0, frames) or with fewer than `least` frames that have values.
  bool mean(int from, int to, int least, double out[3]) const {
    if (from < 0 || to < from || 4 * (static_cast<size_t>(to) + 2) > sum.size()) return false;
    const double n = sum[4 * (to + 1) + 3] - sum[4 * from + 3];
    if (n < least) return false;
    for (int a = 0; a < 3; ++a) out[a] = (sum[4 * (to + 1) + a] - sum[4 * from + a]) / n;
    return true;
  }
};
static_assert(kJudges == 3, "PrefixMeans holds three values per frame");

}  // namespace

// Once per fill, its loops a few passes over the gapped markers' frames:
// kept small in the wasm build (cold.h).
GAPLESS_COLD void find_relocations(const Trial& t, const std::vector<Gap>& gaps, int target_frames,
                                   FillChecks* c) {
  const int frames = std::min(target_frames, static_cast<int>(t.num_frames()));
  const int markers = static_cast<int>(t.num_markers());
  const double mm = mm_per_unit(t.units);
  // The window: a tenth of a second (5 to 30 frames).
  const int W = t.rate > 0 ? static_cast<int>(std::lround(std::clamp(0.1 * t.rate, 5.0, 30.0))) : 10;
  const int need = (W + 1) / 2;
  const int stride = std::max(1, frames / 2000);
  size_t i = 0;
  while (i < gaps.size()) {
    const int m = gaps[i].marker;
    size_t j = i;
    bool any = false;
    for (; j < gaps.size() && gaps[j].marker == m; ++j)
      any = any || gaps[j].start < frames;  // a frozen value is judged at an edge too
    const size_t first_gap = i, end_gap = j;
    i = j;
    if (!any || frames < 4 * W) continue;
    heartbeat();
    std::vector<std::pair<double, int>> still;
    std::vector<double> changes;
    for (int n = 0; n < markers; ++n) {
      if (n == m) continue;
      changes.clear();
      for (int f = W; f < frames; f += stride) {
        if (t.missing(f, m) || t.missing(f, n) || t.missing(f - W, m) || t.missing(f - W, n))
          continue;
        changes.push_back(std::fabs(distance(t, f, m, n) - distance(t, f - W, m, n)));
      }
      if (static_cast<int>(changes.size()) >= kRigidSamples)
        still.push_back({quantile_of(changes, kJudgeQuantile), n});
    }
    if (still.size() < static_cast<size_t>(kJudges)) continue;
    // The kJudges stillest, stillest first (ties: the lower index).
    int judge[kJudges];
    for (int k = 0; k < kJudges; ++k) {
      size_t best = k;
      for (size_t q = k + 1; q < still.size(); ++q)
        if (still[q] < still[best]) best = q;
      std::swap(still[k], still[best]);
      judge[k] = still[k].second;
    }
    // The distances to the judges, every frame; and the marker in the
    // judges' frame, built when a gap is found: how far it moved, for the
    // expectation (a change of distances is only a lower bound on it).
    PrefixMeans dist, local;
    dist.build(frames, [&](int f, double* v) {
      bool ok = !t.missing(f, m);
      for (int k = 0; k < kJudges && ok; ++k) ok = !t.missing(f, judge[k]);
      for (int k = 0; k < kJudges && ok; ++k) v[k] = distance(t, f, m, judge[k]);
      return ok;
    });
    auto mean_of = [&](int from, int to, int least, double* out) {
      return dist.mean(from, to, least, out);
    };
    auto local_mean = [&](int from, int to, int least, double* out) {
      if (local.sum.empty())
        local.build(frames, [&](int f, double* p) { return local_position(t, f, m, judge, p); });
      return local.mean(from, to, least, out);
    };
    // The spans judged, at s: the windows [s - W, s - 1] and
    // [s + span, s + span + W - 1] around a gap (or two gaps) of `span`
    // frames, and for an island the frames [s + offset, s + offset + length
    // - 1] between them (length 0: none). Per judge, how far the distance
    // changes across the span (an island: off the line between the windows);
    // in the judges' frame (`frame`), how far the marker moves.
    struct Shape {
      int span = 0, offset = 0, length = 0;
    };
    using Changes = std::array<double, kJudges>;
    auto change = [&](int s, const Shape& sh, bool frame, double* out) {
      const int n = frame ? 3 : kJudges;
      double before[kJudges], after[kJudges], mid[kJudges];
      const auto mean = [&](int from, int to, int least, double* o) {
        return frame ? local_mean(from, to, least, o) : mean_of(from, to, least, o);
      };
      if (!mean(s - W, s - 1, need, before) || !mean(s + sh.span, s + sh.span + W - 1, need, after))
        return false;
      if (sh.length > 0 && !mean(s + sh.offset, s + sh.offset + sh.length - 1, 1, mid)) return false;
      const double share = (sh.offset + 0.5 * sh.length + 0.5 * W) / (sh.span + W);
      for (int q = 0; q < n; ++q)
        out[q] = sh.length > 0 ? mid[q] - (before[q] + share * (after[q] - before[q]))
                               : after[q] - before[q];
      return true;
    };
    // Per judge, the 95th percentile of the change over 200 to 400 spans
    // elsewhere (away from the gap's own, at `own`); false with fewer than
    // kRelocationNull.
    auto usual_of = [&](const Shape& sh, int own, Changes* usual) {
      std::array<std::vector<double>, kJudges> v;
      const int lo = W, hi = frames - sh.span - W;
      const int step = std::max(1, (hi - lo) / 200);
      for (int s = lo; s <= hi; s += step) {
        if (std::abs(s - own) <= W) continue;
        double x[kJudges];
        if (change(s, sh, false, x))
          for (int k = 0; k < kJudges; ++k) v[k].push_back(std::fabs(x[k]));
      }
      if (static_cast<int>(v[0].size()) < kRelocationNull) return false;
      for (int k = 0; k < kJudges; ++k) (*usual)[k] = quantile_of(v[k], 0.95);
      return true;
    };
    // Whether marker m holds exactly one position over every measured frame
    // of [from, to] (at least `need` of them): a value the exporter kept
    // while the marker was hidden, not a measurement.
    auto frozen = [&](int from, int to) {
      from = std::max(from, 0), to = std::min(to, frames - 1);
      int n = 0, first = -1;
      for (int f = from; f <= to; ++f) {
        if (t.missing(f, m)) continue;
        if (first < 0) first = f;
        for (int a = 0; a < 3; ++a)
          if (t.at(f, m, a) != t.at(first, m, a)) return false;
        ++n;
      }
      return n >= need;
    };
    // How much each distance drifts on its own beside the span [first,
    // last]: between the window next to it and the one beyond, on each
    // side; the larger of the two (0 where a side has no data, or holds a
    // frozen value, whose distances drift as the segment moves on). A
    // relocation leaves them steady; a burst of motion, which changes them
    // across a gap too, does not.
    auto drift_of = [&](int first, int last, Changes* drift) {
      drift->fill(0.0);
      double near[kJudges], far[kJudges];
      if (!frozen(first - W, first - 1) && mean_of(first - W, first - 1, need, near) &&
          mean_of(first - 2 * W, first - W - 1, need, far))
        for (int k = 0; k < kJudges; ++k) (*drift)[k] = std::fabs(near[k] - far[k]);
      if (!frozen(last + 1, last + W) && mean_of(last + 1, last + W, need, near) &&
          mean_of(last + W + 1, last + 2 * W, need, far))
        for (int k = 0; k < kJudges; ++k)
          (*drift)[k] = std::max((*drift)[k], std::fabs(near[k] - far[k]));
    };
    // Records gap g (spanning frames first..last with the gaps it is judged
    // with) when a judge's distance changed by over kRelocationMinMm,
    // kRelocationFactor times its usual change, and steadily.
    auto judge_gap = [&](const Gap& g, int first, int last, const Shape& sh, int island_start,
                         int island_end) {
      if (relocation_of(*c, g)) return;
      double own[kJudges];
      if (!change(first, sh, false, own)) return;
      bool big = false;
      for (double& x : own) x = std::fabs(x), big = big || x * mm > kRelocationMinMm;
      if (!big) return;
      Changes usual, drift;
      if (!usual_of(sh, first, &usual)) return;
      drift_of(first, last, &drift);
      int which = -1;
      double ratio = kRelocationFactor;
      for (int k = 0; k < kJudges; ++k)
        if (own[k] * mm > kRelocationMinMm && usual[k] * mm <= kRelocationUsualMm &&
            own[k] > ratio * usual[k] && drift[k] * kRelocationSteady <= own[k])
          which = k, ratio = own[k] / std::max(usual[k], 1e-12);
      if (which < 0) return;
      Relocation r;
      r.marker = m, r.start = g.start, r.shift = own[which], r.usual = usual[which];
      for (int k = 0; k < kJudges; ++k) r.frame[k] = judge[k];
      r.worst = judge[which];
      r.moved = r.shift;
      // How far it moved, in the judges' frame: only when all three are on
      // its segment (a frame with one across a joint turns with the joint).
      bool one_segment = true;
      for (int k = 0; k < kJudges; ++k) one_segment = one_segment && usual[k] * mm <= kRelocationUsualMm;
      double p[3];
      if (one_segment && change(first, sh, true, p)) {
        const double by = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        if (by > r.moved) r.moved = by;
      }
      r.island_start = island_start, r.island_end = island_end;
      c->relocations.push_back(r);
    };
    // A value frozen next to the gap: the measured frames beside it hold
    // one exact position (a real marker's noise alone moves it) while the
    // judges move on. The fill is anchored to where the marker was when
    // the exporter stopped seeing it.
    for (size_t k = first_gap; k < end_gap; ++k) {
      const Gap& g = gaps[k];
      if (g.start >= frames) continue;
      for (int side = 0; side < 2; ++side) {
        const int edge = side == 0 ? g.start - 1 : g.end + 1, step = side == 0 ? -1 : 1;
        if (edge < 0 || edge >= frames || t.missing(edge, m)) continue;
        int far = edge;
        while (far + step >= 0 && far + step < frames && !t.missing(far + step, m) &&
               t.at(far + step, m, 0) == t.at(edge, m, 0) &&
               t.at(far + step, m, 1) == t.at(edge, m, 1) && t.at(far + step, m, 2) == t.at(edge, m, 2))
          far += step;
        const int run = std::abs(far - edge) + 1;
        if (run < std::max(kFrozenFrames, need) || relocation_of(*c, g)) continue;
        double moves = 0;
        for (int q = 0; q < kJudges; ++q) {
          const int n = judge[q];
          if (t.missing(edge, n) || t.missing(far, n)) continue;
          double e2 = 0;
          for (int a = 0; a < 3; ++a)
            e2 += (t.at(edge, n, a) - t.at(far, n, a)) * (t.at(edge, n, a) - t.at(far, n, a));
          moves = std::max(moves, std::sqrt(e2));
        }
        if (!(moves * mm > kFrozenMovesMm)) continue;
        Relocation r;
        r.marker = m, r.start = g.start, r.moved = moves;
        for (int q = 0; q < kJudges; ++q) r.frame[q] = judge[q];
        r.frozen_start = std::min(edge, far), r.frozen_end = std::max(edge, far);
        c->relocations.push_back(r);
        break;
      }
    }
    // A few measured frames between two gaps (too few for a window), off
    // the line between the windows around both gaps: a ghost or a swapped
    // label, to which both fills are anchored.
    for (size_t k = first_gap; k + 1 < end_gap; ++k) {
      const Gap& a = gaps[k];
      const Gap& b = gaps[k + 1];
      const int from = a.end + 1, to = b.start - 1, length = to - from + 1;
      if (length < 1 || length >= need || a.start <= 0 || b.end >= frames - 1) continue;
      const Shape sh{b.end - a.start + 1, from - a.start, length};
      judge_gap(a, a.start, b.end, sh, from, to);
      if (const Relocation* r = relocation_of(*c, a))
        if (r->island_start == from && !relocation_of(*c, b)) {
          Relocation copy = *r;
          copy.start = b.start;
          c->relocations.push_back(copy);
        }
    }
    // The windows on both sides of a gap.
    for (size_t k = first_gap; k < end_gap; ++k) {
      const Gap& g = gaps[k];
      if (g.start > 0 && g.end < frames - 1) judge_gap(g, g.start, g.end, Shape{g.length(), 0, 0}, -1, -1);
    }
  }
}

const Relocation* relocation_of(const FillChecks& c, const Gap& gap) {
  for (const Relocation& r : c.relocations)
    if (r.marker == gap.marker && r.start == gap.start) return &r;
  return nullptr;
}

void border_jumps(const Trial& t, const FillChecks& c, const Gap& gap, double* jump_start,
                  double* jump_end) {
  *jump_start = *jump_end = kNaN;
  const int m = gap.marker;
  const double ref = c.typical_step[m] > 0 ? c.typical_step[m] : kNaN;
  auto step = [&](int f0, int f1) {
    double e2 = 0;
    for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f1, m, a) - t.at(f0, m, a), 2);
    return std::sqrt(e2) / ref;
  };
  if (!gap.at_start) *jump_start = step(gap.start - 1, gap.start);
  if (!gap.at_end) *jump_end = step(gap.end, gap.end + 1);
}

double range_excess(const FillChecks& c, int m, const std::vector<double>& xyz) {
  const size_t n = xyz.size() / 3;
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    double e2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double lo = c.lo[m * 3 + a], hi = c.hi[m * 3 + a];
      const double rom = hi - lo, v = xyz[i * 3 + a];
      if (!std::isfinite(rom)) return 0.0;
      const double out = v < lo - rom ? lo - rom - v : v > hi + rom ? v - hi - rom : 0.0;
      e2 += out * out;
    }
    sum += std::sqrt(e2);
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

bool raise_for_range(double excess, double* mean, double* max) {
  const double floor = kRangeShare * excess;
  // Compared at float precision, as auto ranks: rounding must not decide.
  if (!(std::isfinite(*mean) && static_cast<float>(floor) > static_cast<float>(*mean)))
    return false;
  *max = *mean > 0 ? *max * floor / *mean : std::max(*max, floor);
  *mean = floor;
  return true;
}

std::string range_raise_warning(double expected, double excess, double mm_per_unit) {
  return "expected error at least " + mm_text(expected * mm_per_unit) +
         " mm: the fill lies on average " + mm_text(excess * mm_per_unit) +
         " mm outside the measured range widened by one range of motion, where no simulated "
         "gap can check it";
}

double segment_excess(const Trial& t, const FillChecks& c, const Gap& gap,
                      const std::vector<double>& xyz,
                      const std::vector<std::vector<Gap>>* filled_by_marker, double* max_excess) {
  const int m = gap.marker;
  if (max_excess) *max_excess = 0;
  if (m < 0 || static_cast<size_t>(m) >= c.rigid.size() || c.rigid[m].empty()) return 0.0;
  // Whether frame f of marker n lies in one of its gaps (sorted by start).
  auto filled = [&](int n, int f) {
    if (!filled_by_marker || static_cast<size_t>(n) >= filled_by_marker->size()) return false;
    const std::vector<Gap>& own = (*filled_by_marker)[n];
    auto after = std::upper_bound(own.begin(), own.end(), f,
                                  [](int frame, const Gap& g) { return frame < g.start; });
    return after != own.begin() && std::prev(after)->end >= f;
  };
  double sum = 0, worst = 0;
  for (int f = gap.start; f <= gap.end; ++f) {
    const double* p = &xyz[static_cast<size_t>(f - gap.start) * 3];
    double frame = 0;
    for (const RigidNeighbour& n : c.rigid[m]) {
      if (t.missing(f, n.marker) || filled(n.marker, f)) continue;
      double e2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double v = p[a] - t.at(f, n.marker, a);
        e2 += v * v;
      }
      const double d = std::sqrt(e2);
      frame = std::max(frame, std::max(n.lo - d, d - n.hi));
    }
    sum += frame;
    worst = std::max(worst, frame);
  }
  if (max_excess) *max_excess = worst;
  return gap.length() > 0 ? sum / gap.length() : 0.0;
}

bool raise_for_segment(double mean_excess, double max_excess, double* mean, double* max) {
  // Compared at float precision, as auto ranks: rounding must not decide.
  if (!(std::isfinite(*mean) && static_cast<float>(mean_excess) > static_cast<float>(*mean)))
    return false;
  *mean = mean_excess;
  *max = std::max(*max, max_excess);
  return true;
}

std::string segment_raise_warning(double expected, double mean_excess, double mm_per_unit) {
  return "expected error at least " + mm_text(expected * mm_per_unit) +
         " mm: the fill's distance to a marker on its segment lies on average " +
         mm_text(mean_excess * mm_per_unit) +
         " mm outside its measured range, which no simulated gap can check";
}

bool leaves_range(const Trial& t, const FillChecks& c, const Gap& gap) {
  std::vector<double> xyz;
  for (int f = gap.start; f <= gap.end; ++f)
    for (int a = 0; a < 3; ++a) xyz.push_back(t.at(f, gap.marker, a));
  return range_excess(c, gap.marker, xyz) > 0;  // some sample outside the box
}

BodyCheck body_check(const Trial& t, const Gap& gap, double mm_per_unit, BodyReachCache* cache) {
  BodyCheck c;
  const int frames = static_cast<int>(t.num_frames()), markers = static_cast<int>(t.num_markers());
  const int m = gap.marker;
  std::vector<int> around;
  for (int d = 0; d < markers; ++d) {
    if (d == m) continue;
    bool ok = true;
    for (int f = gap.start; f <= gap.end && ok; ++f) ok = !t.missing(f, d);
    if (ok) around.push_back(d);
  }
  if (around.size() < 3) return c;
  auto centroid = [&](int f, double* out) {
    for (int a = 0; a < 3; ++a) out[a] = 0;
    for (int d : around)
      for (int a = 0; a < 3; ++a) out[a] += t.at(f, d, a);
    for (int a = 0; a < 3; ++a) out[a] /= static_cast<double>(around.size());
  };
  std::vector<int> key;
  if (cache) {
    key.reserve(around.size() + 1);
    key.push_back(m);
    key.insert(key.end(), around.begin(), around.end());
  }
  const auto known =
      cache ? cache->reach.find(key) : std::map<std::vector<int>, double>::iterator{};
  double reach = -1;
  if (cache && known != cache->reach.end()) {
    reach = known->second;
  } else {
    const int stride = std::max(1, frames / 20000);
    for (int f = 0; f < frames; f += stride) {
      if (t.missing(f, m)) continue;
      bool ok = true;
      for (int d : around) ok = ok && !t.missing(f, d);
      if (!ok) continue;
      double p[3];
      centroid(f, p);
      double e2 = 0;
      for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, m, a) - p[a], 2);
      reach = std::max(reach, std::sqrt(e2));
    }
    if (cache) cache->reach[key] = reach;
  }
  if (reach < 0) return c;
  c.usable = true;
  c.limit = 1.5 * reach + 100.0 / (mm_per_unit > 0 ? mm_per_unit : 1.0);
  c.centroid.resize(static_cast<size_t>(gap.length()) * 3);
  for (int f = gap.start; f <= gap.end; ++f) centroid(f, &c.centroid[(f - gap.start) * 3]);
  return c;
}

bool leaves_body(const BodyCheck& c, const std::vector<double>& fill) {
  if (!c.usable) return false;
  for (size_t i = 0; i + 2 < fill.size() && i + 2 < c.centroid.size(); i += 3) {
    double e2 = 0;
    for (int a = 0; a < 3; ++a) e2 += std::pow(fill[i + a] - c.centroid[i + a], 2);
    if (e2 > c.limit * c.limit) return true;
  }
  return false;
}

std::string range_warning(const Trial& t, const Gap& gap) {
  return t.markers[gap.marker] + " frames " + file_frame(t, gap.start) + "-" +
         file_frame(t, gap.end) +
         ": filled samples lie more than one range of motion outside the measured range; check "
         "this gap";
}

// The warning of a gap whose marker moved on its segment (check_filled_gap).
static GAPLESS_COLD std::string relocation_warning(const Trial& t, const Relocation& r) {
  const double mm = mm_per_unit(t.units);
  const std::string& name = t.markers[r.marker];
  std::string w = name;
  auto judges = [&](const char* between, const char* last) {
    w += t.markers[r.frame[0]];
    w += between;
    w += t.markers[r.frame[1]];
    w += last;
    w += t.markers[r.frame[2]];
  };
  auto usual = [&]() {
    w += "; elsewhere in the trial, 95th percentile ";
    w += mm_text(r.usual * mm);
    w += " mm)";
  };
  if (r.frozen_start >= 0) {
    w += " holds one exact position in frames ";
    w += file_frame(t, r.frozen_start);
    w += '-';
    w += file_frame(t, r.frozen_end);
    w += ", next to the gap, while ";
    judges(", ", " or ");
    w += " moves up to ";
    w += mm_text(r.moved * mm);
    w += " mm: a value the exporter kept while the marker was hidden, to which this fill is "
         "anchored";
  } else if (r.island_start >= 0) {
    const bool one = r.island_start == r.island_end;
    w += one ? "'s measured frame " : "'s measured frames ";
    w += file_frame(t, r.island_start);
    if (!one) {
      w += '-';
      w += file_frame(t, r.island_end);
    }
    w += one ? " between two of its gaps lies " : " between two of its gaps lie ";
    w += mm_text(r.shift * mm);
    w += " mm off its place on its segment (its distance to ";
    w += t.markers[r.worst];
    w += ", against the frames around; judged by ";
    judges(", ", " and ");
    usual();
    w += ": a ghost or a swapped label, to which this fill is anchored";
  } else {
    w += "'s distance to ";
    w += t.markers[r.worst];
    w += " changes by ";
    w += mm_text(r.shift * mm);
    w += " mm across the gap (judged by ";
    judges(", ", " and ");
    usual();
    w += ": it may have come off and been stuck back, or its label moved to another marker";
  }
  return w;
}

// Puts relocation_warning into r.warnings at `at` (once: a review's refill
// checks a fill that carries it already) and raises the expectation of a
// fill that `joins` both borders (it joins two places the marker cannot both
// have had; one that jumps at a border says so itself). Returns the warning.
static GAPLESS_COLD std::string add_relocation_warning(const Trial& t, const Relocation& moved,
                                                      bool joins, size_t at, GapResult& r) {
  const double mm = mm_per_unit(t.units);
  std::string w = relocation_warning(t, moved);
  for (const std::string& x : r.warnings)
    if (x.compare(0, w.size(), w) == 0) return x;
  const double floor = moved.moved / 4;
  if (joins && std::isfinite(r.expected_mean) && r.expected_mean < floor) {
    r.expected_mean = floor;
    if (!(r.expected_max >= floor)) r.expected_max = floor;
    w += "; expected at least ";
    w += mm_text(floor * mm);
    w += " mm, a quarter of how far it moved (";
    w += mm_text(moved.moved * mm);
    w += " mm)";
  }
  r.warnings.insert(r.warnings.begin() + static_cast<std::ptrdiff_t>(at), w);
  return w;
}

std::string check_filled_gap(const Trial& t, const FillChecks& c, GapResult& r,
                             std::vector<std::string>* trial_warnings) {
  const Gap& g = r.gap;
  const int m = g.marker;
  const double mm = mm_per_unit(t.units);
  border_jumps(t, c, g, &r.jump_start, &r.jump_end);
  r.out_of_range = leaves_range(t, c, g);
  if (r.out_of_range) {
    trial_warnings->push_back(range_warning(t, g));
    r.warnings.push_back(
        "filled samples lie more than one range of motion outside the measured range");
  }
  const size_t before = r.warnings.size();
  // A step into or out of the fill of more than kJumpWarning ordinary steps
  // (and over 5 mm) is a visible discontinuity.
  constexpr double kJumpWarning = 10.0;
  bool jumped = false;
  for (double j : {r.jump_start, r.jump_end})
    if (std::isfinite(j) && j > kJumpWarning && j * c.typical_step[m] * mm > 5.0) {
      jumped = true;
      r.warnings.push_back("the fill jumps " + format_shortest(std::round(j)) +
                           " ordinary steps at a border of the gap");
      break;
    }
  // Segment length: the distance to a rigid neighbour leaves its measured
  // range by more than 3 SD and 10 mm somewhere in the fill.
  const RigidNeighbour* worst = nullptr;
  double worst_excess = 0;
  for (const RigidNeighbour& n : c.rigid[m]) {
    double excess = 0;
    for (int f = g.start; f <= g.end; ++f) {
      if (t.missing(f, n.marker) || t.missing(f, m)) continue;
      const double x = distance(t, f, m, n.marker);
      excess = std::max(excess, std::max(n.lo - x, x - n.hi));
    }
    if (excess > std::max(3 * n.sd, 10.0 / mm) && excess > worst_excess)
      worst = &n, worst_excess = excess;
  }
  if (worst)
    r.warnings.push_back("segment length: the distance to " + t.markers[worst->marker] +
                         " leaves its measured " + mm_text(worst->lo * mm) + "-" +
                         mm_text(worst->hi * mm) + " mm by up to " + mm_text(worst_excess * mm) +
                         " mm in the fill");
  // Moved on its segment across the gap (find_relocations): the fill joins
  // two places the marker cannot both have had.
  const Relocation* moved = relocation_of(c, g);
  const std::string moved_warning =
      moved ? add_relocation_warning(t, *moved, !jumped && !g.at_start && !g.at_end, before, r)
            : std::string();
  const std::string geometry =
      r.warnings.size() > before ? r.warnings[before] : moved_warning;
  // Frozen: over at least 10 frames the fill moves under a tenth of what a
  // rigid neighbour moves, and the neighbour moves more than 20 mm.
  if (g.length() >= 10 && !c.rigid[m].empty()) {
    const int n = c.rigid[m].front().marker;
    double own = 0, theirs = 0;
    bool ok = true;
    for (int f = g.start + 1; f <= g.end && ok; ++f) {
      ok = !t.missing(f, n) && !t.missing(f - 1, n) && !t.missing(f, m) && !t.missing(f - 1, m);
      if (!ok) break;
      double e2 = 0, d2 = 0;
      for (int a = 0; a < 3; ++a) {
        e2 += std::pow(t.at(f, m, a) - t.at(f - 1, m, a), 2);
        d2 += std::pow(t.at(f, n, a) - t.at(f - 1, n, a), 2);
      }
      own += std::sqrt(e2), theirs += std::sqrt(d2);
    }
    if (ok && theirs * mm > 20.0 && own < 0.1 * theirs)
      r.warnings.push_back("the fill barely moves: " + mm_text(own * mm) + " mm over " +
                           std::to_string(g.length()) + " frames while " + t.markers[n] +
                           " moves " + mm_text(theirs * mm) + " mm");
  }
  // Constant: over at least 10 frames every sample of the fill is the same
  // point (to 1 nm), where the marker's measured samples move (a measured
  // marker is never that still: its noise alone moves it more). No
  // neighbour needed: a frozen marker without a rigid one is caught here.
  if (g.length() >= 10 && c.typical_step[m] > 0) {
    double largest = 0;
    bool ok = true;
    for (int f = g.start + 1; f <= g.end && ok; ++f) {
      ok = !t.missing(f, m) && !t.missing(f - 1, m);
      for (int a = 0; a < 3 && ok; ++a)
        largest = std::max(largest, std::fabs(t.at(f, m, a) - t.at(f - 1, m, a)));
    }
    if (ok && largest * mm <= 1e-6)
      r.warnings.push_back("the fill is constant: " + std::to_string(g.length()) +
                           " frames at one point, where the marker's measured frames move " +
                           mm_text(c.typical_step[m] * mm) + " mm per frame (median)");
  }
  return geometry;
}

std::string held_reason(Method method, double expected_mm, double limit_mm,
                        const std::string& warning) {
  // The limit to one decimal (25.0 mm), or in full where that would round it
  // (half of 0.3 mm is 0.15 mm, not 0.1).
  const double limit = limit_mm * (warning.empty() ? 1.0 : kWarnedShare);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f", limit);
  double shown = 0;
  const std::string limit_text =
      parse_decimal(buf, &shown) && shown == limit ? buf : format_shortest(limit);
  std::snprintf(buf, sizeof buf, "%.1f", expected_mm);
  return "best candidate " + std::string(method_name(method)) + " expects " + buf + " mm > limit " +
         limit_text + " mm" +
         (warning.empty() ? std::string()
                          : " (half the limit for a fill with a warning: " + warning + ")");
}

std::string unvouched_reason(Method method, double expected_mm) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1f", expected_mm);
  return "best candidate " + std::string(method_name(method)) + " expects " + buf +
         " mm, but the gap's frames move more than " + std::to_string(int(kHarderCap)) +
         " times harder than its simulated gaps (mean acceleration of the nearest markers "
         "measured in it): no simulated gap vouches for a fill there";
}

std::string accepted_over(const std::string& reason, bool unvouched) {
  const std::string best = "best candidate ";
  return (unvouched ? "accepted although held: " : "accepted over the limit: ") +
         (reason.rfind(best, 0) == 0 ? reason.substr(best.size()) : reason);
}

bool accepted(const FillOptions& opt, const Trial& t, const Gap& g) {
  for (const auto& [name, start] : opt.accept)
    if (name == t.markers[g.marker] && start == g.start) return true;
  return false;
}

bool hold_if_warned(Trial& t, const FillOptions& opt, const std::string& warning, GapResult& r) {
  const Gap& g = r.gap;
  const double mm = mm_per_unit(t.units);
  // (held_limit_mm set on a filled gap: auto wrote it accepted over a limit)
  if (warning.empty() || !r.filled || std::isfinite(r.held_limit_mm) ||
      !(r.expected_mean * mm > kWarnedShare * opt.max_expected_error_mm))
    return false;
  const std::string reason =
      held_reason(r.method, r.expected_mean * mm, opt.max_expected_error_mm, warning);
  r.held_limit_mm = kWarnedShare * opt.max_expected_error_mm;
  if (accepted(opt, t, g)) {
    r.warnings.push_back(accepted_over(reason));
    return false;
  }
  r.reason = reason;
  r.held_method = r.method;
  copy_out(t, g, &r.held);
  clear_gap(t, g);
  r.method = Method::Auto;
  r.filled = false;
  r.over_limit = true;
  r.out_of_range = false;
  r.jump_start = r.jump_end = kNaN;
  return true;
}

}  // namespace gapless
