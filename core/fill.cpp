#include "fill.h"

#include <algorithm>
#include <cmath>

#include "interpolate.h"
#include "pca_fill.h"

namespace gapless {

int FillReport::filled_count() const {
  int n = 0;
  for (const GapResult& g : gaps) n += g.filled;
  return n;
}

int FillReport::unfilled_count() const { return static_cast<int>(gaps.size()) - filled_count(); }

const char* method_name(Method method) {
  switch (method) {
    case Method::Pca: return "pca";
    case Method::Pca2013: return "pca2013";
    case Method::Linear: return "linear";
    case Method::Spline: return "spline";
  }
  return "?";
}

bool parse_method(const std::string& text, Method* method) {
  for (Method m : {Method::Pca, Method::Pca2013, Method::Linear, Method::Spline})
    if (text == method_name(m)) {
      *method = m;
      return true;
    }
  return false;
}

namespace {

std::string check_options(const FillOptions& o) {
  if (!(o.sigma_mm > 0) || !std::isfinite(o.sigma_mm)) return "sigma must be a positive number of mm";
  if (!(o.gapped_weight > 0) || !std::isfinite(o.gapped_weight))
    return "the gapped-marker weight must be positive";
  if (!(o.distal_threshold > 0) || !std::isfinite(o.distal_threshold))
    return "the distal threshold must be positive";
  if (!(o.min_cum_sv > 0 && o.min_cum_sv <= 1)) return "min-cum-sv must be in (0, 1]";
  if (o.num_pcs < 1) return "the number of PCs must be at least 1";
  if (!(o.near_weight > 0) || !(o.second_weight > 0)) return "neighbour weights must be positive";
  return "";
}

}  // namespace

Result<FillReport> fill(Trial& trial, const FillOptions& options, const ProgressFn& progress) {
  const std::string bad = check_options(options);
  if (!bad.empty()) return make_error(bad);
  if (trial.xyz.size() != trial.num_frames() * trial.num_markers() * 3)
    return make_error("trial data size does not match frames x markers x 3");
  normalize_missing(trial);
  FillReport report;
  const std::vector<Gap> gaps = find_gaps(trial);
  if (gaps.empty()) return report;

  if (options.method == Method::Pca || options.method == Method::Pca2013) {
    Result<int> r = pca_fill(trial, options, gaps, report, progress);
    if (!r) return make_error(r.error());
    std::sort(report.gaps.begin(), report.gaps.end(), [](const GapResult& a, const GapResult& b) {
      return a.gap.marker != b.gap.marker ? a.gap.marker < b.gap.marker
                                          : a.gap.start < b.gap.start;
    });
    return report;
  }
  int done = 0, total = 0, last_marker = -1;
  for (const Gap& g : gaps) total += g.marker != last_marker, last_marker = g.marker;
  last_marker = gaps.front().marker;
  for (const Gap& gap : gaps) {
    if (gap.marker != last_marker) {
      if (progress) progress(++done, total, trial.markers[last_marker]);
      last_marker = gap.marker;
    }
    const std::string reason = options.method == Method::Linear ? fill_linear(trial, gap)
                                                                : fill_spline(trial, gap);
    GapResult r;
    r.gap = gap;
    r.method = options.method;
    r.filled = reason.empty();
    if (!r.filled) r.reason = "not filled: " + reason;
    report.gaps.push_back(r);
  }
  if (progress) progress(++done, total, trial.markers[last_marker]);
  return report;
}

}  // namespace gapless
