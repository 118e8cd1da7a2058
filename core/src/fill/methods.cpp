#include "methods.h"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

#include "gapless/progress.h"
#include "interpolate.h"
#include "pca_fill.h"

namespace gapless {

Trial coordinates_only(const Trial& t) {
  Trial c;
  c.markers = t.markers;
  c.units = t.units;
  c.rate = t.rate;
  // In pieces, with a heartbeat between them: copying a long trial's
  // coordinates into fresh memory takes about half a second (its page faults).
  constexpr size_t kPiece = size_t{1} << 20;  // doubles (8 MB)
  c.xyz.reserve(t.xyz.size());
  for (size_t i = 0; i < t.xyz.size(); i += kPiece) {
    c.xyz.insert(c.xyz.end(), t.xyz.begin() + i,
                 t.xyz.begin() + std::min(t.xyz.size(), i + kPiece));
    heartbeat();
  }
  return c;
}

void copy_out(const Trial& t, const Gap& g, std::vector<double>* out) {
  out->resize(static_cast<size_t>(g.length()) * 3);
  for (int f = g.start; f <= g.end; ++f)
    for (int a = 0; a < 3; ++a) (*out)[(f - g.start) * 3 + a] = t.at(f, g.marker, a);
}

void copy_in(Trial& t, const Gap& g, const std::vector<double>& xyz) {
  for (int f = g.start; f <= g.end; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, g.marker, a) = xyz[(f - g.start) * 3 + a];
}

void clear_gap(Trial& t, const Gap& g) {
  for (int f = g.start; f <= g.end; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, g.marker, a) = std::numeric_limits<double>::quiet_NaN();
}

ProgressFn progress_part(const ProgressFn& progress, int base, int span, int total) {
  if (!progress) return nullptr;
  return [&progress, base, span, total](int done, int of, const std::string& what) {
    progress(base + (of > 0 ? static_cast<int>(static_cast<long long>(done) * span / of) : span),
             total, what);
  };
}

std::vector<std::string> apply_method(Method method, const Trial& src, Trial& dst,
                                      const std::vector<Gap>& gaps, const FillOptions& opt,
                                      const DonorStats& stats, const MethodRun& run) {
  const std::vector<char>* allowed = run.allowed_donors;
  std::vector<std::string> out(gaps.size());
  if (gaps.empty()) return out;
  if (method == Method::Pca) {
    FillOptions o = opt;
    o.method = Method::Pca;
    o.strategy = Strategy::R2;
    std::vector<int> markers;
    for (const Gap& g : gaps)
      if (std::find(markers.begin(), markers.end(), g.marker) == markers.end())
        markers.push_back(g.marker);
    FillReport r;
    for (int m : markers) {
      // pca as auto and blend run it reconstructs with the solver local uses
      // (ridge by default) on pca R2's weighted, normalised coordinates; the
      // published method (`--method pca`) keeps the truncated-PCA transform.
      Result<int> ok =
          pca_fill(dst, o, gaps, r, run.progress ? *run.progress : ProgressFn(),
                   markers.size() == 1 ? m : -1, run.pca_blended ? opt.solver : Solver::Pca);
      if (!ok) {
        for (std::string& reason : out) reason = ok.error();
        return out;
      }
      if (markers.size() > 1) break;  // one pass filled them all
    }
    // The reasons of the gaps it left, by (marker, start): a pass over both
    // lists, not one over the report per gap (10 000 gaps: 10^8 steps).
    std::map<std::pair<int, int>, const std::string*> left;
    for (const GapResult& g : r.gaps)
      if (!g.filled) left.emplace(std::make_pair(g.gap.marker, g.gap.start), &g.reason);
    for (size_t i = 0; i < gaps.size(); ++i) {
      const auto it = left.find({gaps[i].marker, gaps[i].start});
      if (it != left.end()) out[i] = *it->second;
    }
    if (opt.blend && run.pca_blended)
      for (size_t i = 0; i < gaps.size(); ++i) {
        if (i % 256 == 0) heartbeat();
        if (out[i].empty()) blend_borders(dst, dst, gaps[i], blend_bounds(gaps, i, opt.trial_starts));
      }
    return out;
  }
  if (method == Method::Blend) {
    // One working copy of the coordinates, as in auto: the pca fill, kept
    // per gap, then the gaps cleared and the local fill written into it.
    Trial w = coordinates_only(src);
    // pca as auto runs it (blended borders)
    const std::vector<std::string> wp =
        apply_method(Method::Pca, w, w, gaps, opt, stats, {true, allowed});
    std::vector<std::vector<double>> pca_xyz(gaps.size());
    for (size_t i = 0; i < gaps.size(); ++i)
      if (wp[i].empty()) copy_out(w, gaps[i], &pca_xyz[i]);
    for (const Gap& g : gaps)
      for (int f = g.start; f <= g.end; ++f)
        for (int a = 0; a < 3; ++a) w.at(f, g.marker, a) = src.at(f, g.marker, a);
    const std::vector<std::string> wl =
        apply_method(Method::Local, src, w, gaps, opt, stats, {false, allowed});
    for (size_t i = 0; i < gaps.size(); ++i) {
      out[i] = !wp[i].empty() ? "pca: " + wp[i] : !wl[i].empty() ? "local: " + wl[i] : "";
      if (!out[i].empty()) continue;
      const Gap& g = gaps[i];
      for (int f = g.start; f <= g.end; ++f)
        for (int a = 0; a < 3; ++a)
          dst.at(f, g.marker, a) =
              blend_average(pca_xyz[i][(f - g.start) * 3 + a], w.at(f, g.marker, a));
    }
    return out;
  }
  if (method == Method::Local) {
    out = fill_local(src, dst, gaps, opt, stats,
                     std::vector<const std::vector<char>*>(gaps.size(), allowed),
                     run.progress ? *run.progress : ProgressFn());
    if (opt.blend)
      for (size_t i = 0; i < gaps.size(); ++i)
        if (out[i].empty()) blend_borders(src, dst, gaps[i], blend_bounds(gaps, i, opt.trial_starts));
    return out;
  }
  for (size_t i = 0; i < gaps.size(); ++i) {
    switch (method) {
      case Method::Linear:
        out[i] = fill_linear(src, dst, gaps[i]);
        break;
      case Method::Spline:
        out[i] = fill_spline(src, dst, gaps[i], opt.trial_starts);
        break;
      case Method::Rigid:
        out[i] = fill_rigid(src, dst, gaps[i], stats, allowed);
        break;
      case Method::Pattern:
        out[i] = fill_pattern(src, dst, gaps[i], stats, allowed);
        break;
      default:
        out[i] = "method not available here";
    }
  }
  return out;
}

}  // namespace gapless
