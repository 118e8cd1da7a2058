#include "fill_checks.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gapless {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

FillChecks fill_checks(const Trial& t, const std::vector<int>& gapped) {
  const int frames = static_cast<int>(t.num_frames()), markers = static_cast<int>(t.num_markers());
  FillChecks c;
  c.typical_step.assign(markers, kNaN);
  c.lo.assign(markers * 3, kNaN);
  c.hi.assign(markers * 3, kNaN);
  c.mm_per_unit = mm_per_unit(t.units);
  c.centroid.assign(static_cast<size_t>(frames) * 3, kNaN);
  c.reach.assign(markers, kNaN);
  for (int f = 0; f < frames; ++f) {
    double s[3] = {0, 0, 0};
    int n = 0;
    for (int m = 0; m < markers; ++m) {
      if (t.missing(f, m)) continue;
      for (int a = 0; a < 3; ++a) s[a] += t.at(f, m, a);
      ++n;
    }
    if (n)
      for (int a = 0; a < 3; ++a) c.centroid[f * 3 + a] = s[a] / n;
  }
  const int stride = std::max(1, frames / 20000);
  for (int m : gapped) {
    double reach = 0;
    for (int f = 0; f < frames; ++f) {
      if (t.missing(f, m)) continue;
      double e2 = 0;
      for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, m, a) - c.centroid[f * 3 + a], 2);
      reach = std::max(reach, std::sqrt(e2));
    }
    c.reach[m] = reach;
    std::vector<double> steps;
    for (int f = 1; f < frames; f += stride) {
      if (t.missing(f, m) || t.missing(f - 1, m)) continue;
      double e2 = 0;
      for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, m, a) - t.at(f - 1, m, a), 2);
      steps.push_back(std::sqrt(e2));
    }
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

bool leaves_range(const Trial& t, const FillChecks& c, const Gap& gap) {
  const int m = gap.marker;
  for (int f = gap.start; f <= gap.end; ++f)
    for (int a = 0; a < 3; ++a) {
      const double lo = c.lo[m * 3 + a], hi = c.hi[m * 3 + a];
      const double rom = hi - lo, v = t.at(f, m, a);
      if (std::isfinite(rom) && (v < lo - rom || v > hi + rom)) return true;
    }
  return false;
}

bool leaves_body(const Trial& t, const FillChecks& c, const Gap& gap) {
  const int m = gap.marker;
  if (!std::isfinite(c.reach[m])) return false;
  const double limit = 1.5 * c.reach[m] + 100.0 / (c.mm_per_unit > 0 ? c.mm_per_unit : 1.0);
  for (int f = gap.start; f <= gap.end; ++f) {
    double e2 = 0;
    for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, m, a) - c.centroid[f * 3 + a], 2);
    if (e2 > limit * limit) return true;  // false for a NaN centroid
  }
  return false;
}

std::string range_warning(const Trial& t, const Gap& gap) {
  return t.markers[gap.marker] + " frames " + std::to_string(gap.start) + "-" +
         std::to_string(gap.end) +
         ": filled samples lie more than one range of motion outside the measured range; check "
         "this gap";
}

}  // namespace gapless
