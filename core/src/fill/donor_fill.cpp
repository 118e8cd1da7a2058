#include "donor_fill.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "gapless/progress.h"
#include "parallel.h"
#include "pca_fill.h"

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
  const double* row =
      (ascending ? s.dist_sd.data() : s.corr.data()) + static_cast<size_t>(s.row_of[g]) * s.markers;
  std::vector<int> order;
  for (int m = 0; m < s.markers; ++m)
    if (m != g && std::isfinite(row[m])) order.push_back(m);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return ascending ? row[a] < row[b] : row[a] > row[b]; });
  return order;
}

// An orthonormal frame on three donor positions; false when they are
// collinear (the sine of the angle at `a` at most `min_sine`).
bool frame(const Vec3& a, const Vec3& b, const Vec3& c, Eigen::Matrix3d* r,
           double min_sine = 1e-6) {
  const Vec3 u = b - a, v = c - a;
  const Vec3 n = u.cross(v);
  if (u.norm() <= 0 || n.norm() <= min_sine * u.norm() * v.norm()) return false;
  const Vec3 e1 = u.normalized(), e3 = n.normalized();
  r->col(0) = e1;
  r->col(1) = e3.cross(e1);
  r->col(2) = e3;
  return true;
}

// The three donors of a segment frame for gap `gap`: best-ranked by distance
// SD (at most `max_sd`), allowed, measured over [first, last] and not
// collinear at `first`. Empty when there are not three.
std::vector<int> segment_donors(const Trial& t, const DonorStats& s, int g, int first, int last,
                                const std::vector<char>* allowed, double max_sd, double min_sine) {
  std::vector<int> donors;
  const double* sd = s.dist_sd.data() + static_cast<size_t>(s.row_of[g]) * s.markers;
  for (int m : ranked(s, g, /*ascending=*/true)) {
    if (sd[m] > max_sd) break;  // ranked: the rest vary even more
    if (allowed && !(*allowed)[m]) continue;
    if (!present_over(t, m, first, last)) continue;
    donors.push_back(m);
    if (donors.size() < 3) continue;
    Eigen::Matrix3d r;
    if (frame(pos(t, first, donors[0]), pos(t, first, donors[1]), pos(t, first, donors[2]), &r,
              min_sine))
      return donors;
    donors.pop_back();  // collinear with the first two: try the next one
  }
  return {};
}

// Local frames need a well-shaped triangle: the angle at the first donor
// between 6 and 174 degrees.
constexpr double kLocalMinSine = 0.1;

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
    heartbeat();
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
  const std::vector<int> donors =
      segment_donors(t, s, g, first, last, allowed, s.max_rigid_sd, 1e-6);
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
  Vec3 l0 = Vec3::Zero(), l1 = Vec3::Zero();  // at least one end is measured (above)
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

std::vector<std::string> fill_local(const Trial& t, Trial& dst, const std::vector<Gap>& gaps,
                                    const FillOptions& opt, const DonorStats& s,
                                    const std::vector<const std::vector<char>*>& allowed,
                                    const ProgressFn& progress) {
  std::vector<std::string> out(gaps.size());
  const int frames = static_cast<int>(t.num_frames()), markers = static_cast<int>(t.num_markers());
  // Gaps grouped by (marker, donors): each group is one PCA in one frame.
  std::map<std::vector<int>, std::vector<size_t>> groups;
  for (size_t i = 0; i < gaps.size(); ++i) {
    const Gap& gap = gaps[i];
    if (gap.at_start && gap.at_end) {
      out[i] = "marker never measured in this trial";
      continue;
    }
    const int first = gap.at_start ? gap.start : gap.start - 1;
    const int last = gap.at_end ? gap.end : gap.end + 1;
    std::vector<int> key =
        segment_donors(t, s, gap.marker, first, last, i < allowed.size() ? allowed[i] : nullptr,
                       std::numeric_limits<double>::infinity(), kLocalMinSine);
    if (key.empty()) {
      out[i] =
          "fewer than 3 markers (not collinear) are measured throughout the gap to carry a "
          "segment frame";
      continue;
    }
    key.push_back(gap.marker);
    groups[key].push_back(i);
  }
  FillOptions o = opt;
  o.method = Method::Pca;
  o.strategy = Strategy::R2;
  o.threads = 1;  // a group is one piece
  // Written after every group is done: `dst` may be `t`, and no group may
  // train on another's fill. Each group writes its own list (its gaps are
  // its own), so groups run on threads alike (parallel.h), each thread with
  // its copy of the trial in the segment frame: as many as the larger of
  // FillOptions::thread_copy_bytes and one more trial's worth of copies
  // allow (on a long trial two threads, and the peak grows by one copy).
  std::vector<std::vector<std::pair<size_t, Vec3>>> writes(groups.size());  // (xyz index / 3, position)
  std::vector<std::pair<const std::vector<int>*, const std::vector<size_t>*>> list;
  for (const auto& [key, members] : groups) list.push_back({&key, &members});
  const size_t copy_bytes = std::max<size_t>(1, t.xyz.size() * sizeof(double));
  const size_t extra = std::max(opt.thread_copy_bytes, copy_bytes);
  const int threads = std::max(
      1, std::min({opt.threads, static_cast<int>(list.size()), 1 + static_cast<int>(extra / copy_bytes)}));
  std::vector<Trial> locals(threads);
  for (Trial& local : locals) {
    local.markers = t.markers;
    local.units = t.units;
    local.rate = t.rate;
  }
  // Room for every frame at once: a group with more rows than the last
  // would otherwise reallocate the copy, and the freed smaller block stays
  // in the heap (on a 120 000-frame trial, 290 MB of auto's peak).
  auto reserve = [&](Trial& local) {
    if (local.xyz.capacity() > 0) return;
    local.frame_numbers.reserve(frames);
    local.times.reserve(frames);
    local.xyz.reserve(static_cast<size_t>(frames) * markers * 3);
  };
  auto run_group = [&](int gi, int slot) {
    const std::vector<int>& key = *list[gi].first;
    const std::vector<size_t>& members = *list[gi].second;
    Trial& local = locals[slot];
    reserve(local);
    heartbeat();
    const int g = key[3];
    // The trial in this segment's frame, over the frames where the segment
    // is measured and not degenerate (row r of `local` is frame rows[r]).
    std::vector<int> rows;
    std::vector<Eigen::Matrix3d> rot;
    std::vector<Vec3> origin;
    std::vector<int> row_of(frames, -1);
    for (int f = 0; f < frames; ++f) {
      if (f % 16384 == 0) heartbeat();
      if (t.missing(f, key[0]) || t.missing(f, key[1]) || t.missing(f, key[2])) continue;
      Eigen::Matrix3d r;
      const Vec3 o = pos(t, f, key[0]);
      if (!frame(o, pos(t, f, key[1]), pos(t, f, key[2]), &r)) continue;
      row_of[f] = static_cast<int>(rows.size());
      rows.push_back(f);
      rot.push_back(r);
      origin.push_back(o);
    }
    // One buffer for every group of a thread (a long trial's copy is
    // hundreds of MB: allocating it per group was a tenth of auto's time in
    // page faults).
    local.frame_numbers.resize(rows.size());
    local.times.resize(rows.size());
    local.xyz.resize(rows.size() * markers * 3);
    for (size_t r = 0; r < rows.size(); ++r) {
      if (r % 8192 == 0) heartbeat();
      for (int m = 0; m < markers; ++m) {
        double* out = &local.xyz[(r * markers + m) * 3];
        if (t.missing(rows[r], m)) {
          out[0] = out[1] = out[2] = kNaN;
          continue;
        }
        const Vec3 l = rot[r].transpose() * (pos(t, rows[r], m) - origin[r]);
        for (int a = 0; a < 3; ++a) out[a] = l[a];
      }
    }
    FillReport report;
    const std::vector<Gap> local_gaps = find_gaps(local);
    Result<int> ok = pca_fill(local, o, local_gaps, report, nullptr, g, opt.solver);
    std::string why = ok ? "" : ok.error();
    if (why.empty())
      for (const GapResult& r : report.gaps)
        if (!r.filled) {
          why = r.reason;
          break;
        }
    for (size_t i : members) {
      const Gap& gap = gaps[i];
      bool filled = true;
      for (int f = gap.start; f <= gap.end && filled; ++f)
        filled = row_of[f] >= 0 && !local.missing(row_of[f], g);
      if (!filled) {
        out[i] =
            "local PCA: " + (why.empty() ? std::string("the segment frame is degenerate") : why);
        continue;
      }
      for (int f = gap.start; f <= gap.end; ++f) {
        const int r = row_of[f];
        const Vec3 l(local.at(r, g, 0), local.at(r, g, 1), local.at(r, g, 2));
        writes[gi].push_back({static_cast<size_t>(f) * markers + g, origin[r] + rot[r] * l});
      }
    }
  };
  int groups_done = 0;
  parallel_for(static_cast<int>(list.size()), threads, run_group, [&](int gi) {
    ++groups_done;
    if (progress && groups_done < static_cast<int>(list.size()))
      progress(groups_done, static_cast<int>(list.size()), t.markers[(*list[gi].first)[3]] + " (local)");
  });
  if (progress && !groups.empty()) progress(groups_done, static_cast<int>(groups.size()), "local");
  for (const auto& group : writes)
    for (const auto& [k, p] : group)
      for (int a = 0; a < 3; ++a) dst.xyz[k * 3 + a] = p[a];
  return out;
}

}  // namespace gapless
