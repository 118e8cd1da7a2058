// Training on other trials (fill_trained, see gapless/fill.h).
//
// One joined trial: the target's frames first, then each training trial's,
// with the target's markers in the target's order, in the target's units.
// The gaps are the target's alone (found on its frames, so an end gap of the
// target stays an end gap and no method reaches past it), and the fill runs on
// the joined trial with them; the target's filled samples are copied back.
// Inside the fill, the training frames only add measured frames: the PCA
// learns from every frame where its markers are measured, and self-validation
// punches its simulated gaps there too (never across two trials: the
// trial_starts option splits the measured runs).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fill_gaps.h"
#include "format_number.h"
#include "gapless/fill.h"
#include "gapless/options.h"

namespace gapless {

namespace {

// The part after a "Subject:" prefix (Vicon names markers "Sub01:LKNE").
std::string bare(const std::string& name) {
  const auto colon = name.rfind(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

// Per target marker, its index in `training` (-1: absent): the same name, or
// else the same name without a subject prefix when that is unambiguous.
std::vector<int> match_markers(const Trial& target, const Trial& training) {
  std::vector<int> of(target.num_markers(), -1);
  for (size_t m = 0; m < target.num_markers(); ++m) {
    for (size_t k = 0; k < training.num_markers() && of[m] < 0; ++k)
      if (training.markers[k] == target.markers[m]) of[m] = static_cast<int>(k);
    if (of[m] >= 0) continue;
    int found = -1, count = 0;
    for (size_t k = 0; k < training.num_markers(); ++k)
      if (bare(training.markers[k]) == bare(target.markers[m])) found = static_cast<int>(k), ++count;
    if (count == 1) of[m] = found;
  }
  return of;
}

std::string name_list(const std::vector<std::string>& names) {
  constexpr size_t kShown = 6;
  std::string out;
  for (size_t i = 0; i < names.size() && i < kShown; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > kShown) out += " and " + std::to_string(names.size() - kShown) + " more";
  return out;
}

}  // namespace

Result<FillReport> fill_trained(Trial& target, const std::vector<TrainingTrial>& training,
                                const FillOptions& options, const ProgressFn& progress) {
  const std::string bad = check_options(options);
  if (!bad.empty()) return make_error(bad);
  if (target.xyz.size() != target.num_frames() * target.num_markers() * 3)
    return make_error("trial data size does not match frames x markers x 3");
  const int frames = static_cast<int>(target.num_frames());
  const int markers = static_cast<int>(target.num_markers());
  std::vector<std::string> warnings;
  std::vector<std::vector<int>> maps;
  for (const TrainingTrial& tr : training) {
    if (!tr.trial) return make_error("training trial " + tr.name + " is missing");
    const Trial& t = *tr.trial;
    if (t.xyz.size() != t.num_frames() * t.num_markers() * 3)
      return make_error("training trial " + tr.name + ": data size does not match frames x markers x 3");
    maps.push_back(match_markers(target, t));
    const std::vector<int>& of = maps.back();
    if (std::count(of.begin(), of.end(), -1) == markers)
      return make_error("training trial " + tr.name +
                        " shares no marker name with the trial to fill (its markers: " +
                        name_list(t.markers) + ")");
    std::vector<std::string> extra;
    for (size_t k = 0; k < t.num_markers(); ++k)
      if (std::find(of.begin(), of.end(), static_cast<int>(k)) == of.end())
        extra.push_back(t.markers[k]);
    if (!extra.empty())
      warnings.push_back("training trial " + tr.name + ": " + std::to_string(extra.size()) +
                         " markers the trial to fill does not have are ignored (" +
                         name_list(extra) + ")");
    if (t.rate > 0 && target.rate > 0 && t.rate != target.rate)
      warnings.push_back("training trial " + tr.name + " is recorded at " +
                         format_shortest(t.rate) + " Hz, the trial to fill at " +
                         format_shortest(target.rate) +
                         " Hz: its simulated gaps are as many frames long, not as long in time");
  }
  normalize_missing(target);
  if (training.empty()) return fill(target, options, progress);

  // The joined trial: the coordinates the fill reads, and what its messages
  // and its storable check need of the target.
  Trial joined;
  joined.markers = target.markers;
  joined.units = target.units;
  joined.rate = target.rate;
  joined.source.storable_step = target.source.storable_step;
  joined.source.storable_steps = target.source.storable_steps;
  joined.source.storable_range = target.source.storable_range;
  joined.xyz = target.xyz;
  joined.frame_numbers = target.frame_numbers;
  joined.frame_numbers.resize(frames, std::nan(""));
  FillOptions opt = options;
  opt.trial_starts.clear();
  std::vector<std::vector<char>> measured(training.size(), std::vector<char>(markers, 0));
  for (size_t i = 0; i < training.size(); ++i) {
    const Trial& t = *training[i].trial;
    const int n = static_cast<int>(t.num_frames());
    if (n == 0) continue;
    opt.trial_starts.push_back(static_cast<int>(joined.num_frames()));
    const double scale = mm_per_unit(t.units) / mm_per_unit(target.units);
    const size_t base = joined.xyz.size();
    joined.xyz.resize(base + static_cast<size_t>(n) * markers * 3, std::nan(""));
    for (int f = 0; f < n; ++f)
      for (int m = 0; m < markers; ++m) {
        const int k = maps[i][m];
        if (k < 0 || t.missing(f, k)) continue;
        measured[i][m] = 1;
        for (int a = 0; a < 3; ++a)
          joined.xyz[base + (static_cast<size_t>(f) * markers + m) * 3 + a] =
              scale == 1.0 ? t.at(f, k, a) : t.at(f, k, a) * scale;
      }
    for (int f = 0; f < n; ++f)
      joined.frame_numbers.push_back(t.frame_numbers.size() == static_cast<size_t>(n)
                                         ? t.frame_numbers[f]
                                         : f + 1);
  }

  const std::vector<Gap> gaps = find_gaps(target);
  std::vector<std::string> untrained;
  for (int m = 0; m < markers; ++m) {
    bool gapped = false, anywhere = false;
    for (const Gap& g : gaps) gapped |= g.marker == m;
    for (const std::vector<char>& has : measured) anywhere |= has[m] != 0;
    if (gapped && !anywhere) untrained.push_back(target.markers[m]);
  }
  if (!untrained.empty())
    warnings.push_back("no training trial measures " + name_list(untrained) +
                       ": their fills learn from this trial alone");

  Result<FillReport> r = fill_gaps(joined, opt, gaps, frames, progress);
  if (!r) return r;
  // Back into the target: only its missing samples change.
  for (size_t i = 0; i < target.xyz.size(); ++i)
    if (std::isnan(target.xyz[i])) target.xyz[i] = joined.xyz[i];
  for (const TrainingTrial& tr : training) r->trained_on.push_back(tr.name);
  for (GapResult& g : r->gaps)
    for (size_t i = 0; i < training.size(); ++i)
      if (measured[i][g.gap.marker]) g.trained_on.push_back(training[i].name);
  r->warnings.insert(r->warnings.begin(), warnings.begin(), warnings.end());
  return r;
}

}  // namespace gapless
