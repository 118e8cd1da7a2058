#include "donor_fill.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gapless {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMinFramesForStats = 10;

using Vec3 = Eigen::Vector3d;

Vec3 pos(const Trial& t, int f, int m) { return {t.at(f, m, 0), t.at(f, m, 1), t.at(f, m, 2)}; }

// The donor must be measured over the gap and at the reference frames.
bool present_over(const Trial& t, int m, int first, int last) {
  for (int f = first; f <= last; ++f)
    if (t.missing(f, m)) return false;
  return true;
}

// Markers ranked best-first by `score` (ascending when `ascending`).
std::vector<int> ranked(const DonorStats& s, int g, bool ascending) {
  const double* row = (ascending ? s.dist_sd.data() : s.corr.data()) +
                      static_cast<size_t>(s.row_of[g]) * s.markers;
  std::vector<int> order;
  for (int m = 0; m < s.markers; ++m)
    if (m != g && std::isfinite(row[m])) order.push_back(m);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return ascending ? row[a] < row[b] : row[a] > row[b];
  });
  return order;
}

// An orthonormal frame on three donor positions; false when they are collinear.
bool frame(const Vec3& a, const Vec3& b, const Vec3& c, Eigen::Matrix3d* r) {
  const Vec3 u = b - a, v = c - a;
  const Vec3 n = u.cross(v);
  if (u.norm() <= 0 || n.norm() <= 1e-6 * u.norm() * v.norm()) return false;
  const Vec3 e1 = u.normalized(), e3 = n.normalized();
  r->col(0) = e1;
  r->col(1) = e3.cross(e1);
  r->col(2) = e3;
  return true;
}

}  // namespace

DonorStats donor_stats(const Trial& t, const std::vector<int>& gapped) {
  DonorStats s;
  const int frames = static_cast<int>(t.num_frames());
  s.markers = static_cast<int>(t.num_markers());
  s.max_rigid_sd = kRigidMaxDistanceSdMm / mm_per_unit(t.units);
  s.row_of.assign(s.markers, -1);
  for (size_t i = 0; i < gapped.size(); ++i) s.row_of[gapped[i]] = static_cast<int>(i);
  s.dist_sd.assign(gapped.size() * s.markers, kNaN);
  s.corr.assign(gapped.size() * s.markers, kNaN);
  // Donor choice is a ranking: a regular subsample of long trials ranks alike.
  const int stride = std::max(1, frames / 4000);
  for (size_t i = 0; i < gapped.size(); ++i) {
    const int g = gapped[i];
    for (int m = 0; m < s.markers; ++m) {
      if (m == g) continue;
      double n = 0, sd = 0, sdd = 0;
      double sx[3] = {}, sy[3] = {}, sxx[3] = {}, syy[3] = {}, sxy[3] = {};
      for (int f = 0; f < frames; f += stride) {
        if (t.missing(f, g) || t.missing(f, m)) continue;
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double x = t.at(f, g, a), y = t.at(f, m, a);
          d2 += (x - y) * (x - y);
          sx[a] += x, sy[a] += y, sxx[a] += x * x, syy[a] += y * y, sxy[a] += x * y;
        }
        const double d = std::sqrt(d2);
        sd += d, sdd += d * d, n += 1;
      }
      if (n < kMinFramesForStats) continue;
      const double mean = sd / n;
      s.dist_sd[i * s.markers + m] = std::sqrt(std::max(0.0, sdd / n - mean * mean));
      double r = 0;
      for (int a = 0; a < 3; ++a) {
        const double vx = sxx[a] - sx[a] * sx[a] / n, vy = syy[a] - sy[a] * sy[a] / n;
        const double cxy = sxy[a] - sx[a] * sy[a] / n;
        r += vx > 0 && vy > 0 ? cxy / std::sqrt(vx * vy) : 0.0;
      }
      s.corr[i * s.markers + m] = r / 3;
    }
  }
  return s;
}

std::string fill_rigid(const Trial& t, Trial& dst, const Gap& gap, const DonorStats& s,
                       const std::vector<char>* allowed) {
  if (gap.at_start && gap.at_end) return "marker never measured in this trial";
  const int g = gap.marker;
  const int before = gap.at_start ? -1 : gap.start - 1, after = gap.at_end ? -1 : gap.end + 1;
  const int first = before >= 0 ? before : gap.start, last = after >= 0 ? after : gap.end;
  std::vector<int> donors;
  const double* sd = s.dist_sd.data() + static_cast<size_t>(s.row_of[g]) * s.markers;
  for (int m : ranked(s, g, /*ascending=*/true)) {
    if (sd[m] > s.max_rigid_sd) break;  // ranked: the rest vary even more
    if (allowed && !(*allowed)[m]) continue;
    if (!present_over(t, m, first, last)) continue;
    donors.push_back(m);
    if (donors.size() < 3) continue;
    Eigen::Matrix3d r;
    if (frame(pos(t, first, donors[0]), pos(t, first, donors[1]), pos(t, first, donors[2]), &r))
      break;
    donors.pop_back();  // collinear with the first two: try the next one
  }
  if (donors.size() < 3)
    return "fewer than 3 markers rigid with it (distance SD <= 10 mm) are measured throughout "
           "the gap";
  // The marker's coordinates in the donors' frame at each measured end.
  auto local_at = [&](int f, Vec3* out) {
    Eigen::Matrix3d r;
    const Vec3 o = pos(t, f, donors[0]);
    if (!frame(o, pos(t, f, donors[1]), pos(t, f, donors[2]), &r)) return false;
    *out = r.transpose() * (pos(t, f, g) - o);
    return true;
  };
  Vec3 l0, l1;
  if (before >= 0 && !local_at(before, &l0)) return "rigid-body donors are collinear";
  if (after >= 0 && !local_at(after, &l1)) return "rigid-body donors are collinear";
  if (before < 0) l0 = l1;
  if (after < 0) l1 = l0;
  for (int f = gap.start; f <= gap.end; ++f) {
    const double w = before >= 0 && after >= 0 ? double(f - before) / (after - before) : 0.0;
    Eigen::Matrix3d r;
    const Vec3 o = pos(t, f, donors[0]);
    if (!frame(o, pos(t, f, donors[1]), pos(t, f, donors[2]), &r)) {
      for (int ff = gap.start; ff < f; ++ff)
        for (int a = 0; a < 3; ++a) dst.at(ff, g, a) = kNaN;
      return "rigid-body donors become collinear inside the gap";
    }
    const Vec3 p = o + r * ((1 - w) * l0 + w * l1);
    for (int a = 0; a < 3; ++a) dst.at(f, g, a) = p[a];
  }
  return "";
}

std::string fill_pattern(const Trial& t, Trial& dst, const Gap& gap, const DonorStats& s,
                         const std::vector<char>* allowed) {
  if (gap.at_start && gap.at_end) return "marker never measured in this trial";
  const int g = gap.marker;
  const int before = gap.at_start ? -1 : gap.start - 1, after = gap.at_end ? -1 : gap.end + 1;
  const int first = before >= 0 ? before : gap.start, last = after >= 0 ? after : gap.end;
  int donor = -1;
  const double* corr = s.corr.data() + static_cast<size_t>(s.row_of[g]) * s.markers;
  for (int m : ranked(s, g, /*ascending=*/false)) {
    if (corr[m] < kPatternMinCorrelation) break;  // ranked: the rest correlate even less
    if (allowed && !(*allowed)[m]) continue;
    if (present_over(t, m, first, last)) {
      donor = m;
      break;
    }
  }
  if (donor < 0) return "no marker correlated with it (r >= 0.5) is measured throughout the gap";
  const Vec3 o0 = before >= 0 ? Vec3(pos(t, before, g) - pos(t, before, donor)) : Vec3::Zero();
  const Vec3 o1 = after >= 0 ? Vec3(pos(t, after, g) - pos(t, after, donor)) : o0;
  const Vec3 start_offset = before >= 0 ? o0 : o1;
  for (int f = gap.start; f <= gap.end; ++f) {
    const double w = before >= 0 && after >= 0 ? double(f - before) / (after - before) : 0.0;
    const Vec3 p = pos(t, f, donor) + (1 - w) * start_offset + w * o1;
    for (int a = 0; a < 3; ++a) dst.at(f, g, a) = p[a];
  }
  return "";
}

}  // namespace gapless
