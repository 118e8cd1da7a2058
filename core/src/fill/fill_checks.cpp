#include "fill_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>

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
  std::sort(out.begin(), out.end(), [](const RigidNeighbour& a, const RigidNeighbour& b) {
    return a.sd / a.mean < b.sd / b.mean || (a.sd / a.mean == b.sd / b.mean && a.marker < b.marker);
  });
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
  for (double j : {r.jump_start, r.jump_end})
    if (std::isfinite(j) && j > kJumpWarning && j * c.typical_step[m] * mm > 5.0) {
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
  const std::string geometry = r.warnings.size() > before ? r.warnings[before] : std::string();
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
