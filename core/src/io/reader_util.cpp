#include "reader_util.h"

#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "text_util.h"

namespace gapless::reader {

void MissingSpelling::add(std::string_view cell) {
  cell = text::trim(cell);
  if (cell.empty()) {
    ++empty_;
  } else {
    ++other_;
    if (spelling_.empty()) spelling_ = std::string(cell);
  }
}

std::string empty_message(std::string_view bytes) {
  if (bytes.empty()) return "empty file (0 bytes)";
  if (text::only_whitespace(bytes)) return "empty file: it holds only whitespace";
  return "";
}

std::string check_size(std::size_t frames, std::size_t markers, std::size_t bytes,
                       std::size_t line) {
  const double cells = static_cast<double>(frames) * static_cast<double>(markers) * 3.0;
  const double allowed = 4.0 * static_cast<double>(bytes) + 1048576.0;
  if (cells <= allowed) return "";
  return "line " + std::to_string(line) + ": a row with " + std::to_string(markers) +
         " markers across " + std::to_string(frames) +
         " rows would need far more memory than the file's size justifies";
}

void name_markers(std::vector<std::string>& names, std::vector<std::string>& warnings) {
  std::unordered_set<std::string> seen;
  // Next suffix to try per duplicated name: renaming stays linear even when a
  // file repeats one name thousands of times.
  std::unordered_map<std::string, int> next;
  constexpr std::size_t kMaxWarnings = 20;
  std::size_t renamed = 0;
  std::string unnamed;
  std::size_t blank = 0;
  for (std::size_t m = 0; m < names.size(); ++m)
    if (names[m].empty()) {
      names[m] = "Unnamed_" + std::to_string(m + 1);
      if (++blank <= kMaxWarnings) unnamed += (blank > 1 ? ", " : "") + std::to_string(m + 1);
    }
  if (blank)
    warnings.push_back(std::to_string(blank) + " marker(s) have no name in the file, named " +
                       "Unnamed_N by position: marker(s) " + unnamed + (blank > kMaxWarnings ? ", ..." : ""));
  for (std::size_t m = 0; m < names.size(); ++m) {
    if (seen.insert(names[m]).second) continue;
    int& k = next.emplace(names[m], 2).first->second;
    std::string unique;
    for (;; ++k) {
      unique = names[m] + "_" + std::to_string(k);
      if (seen.count(unique) == 0) break;
    }
    ++k;
    if (++renamed <= kMaxWarnings)
      warnings.push_back("marker " + std::to_string(m + 1) + ": duplicate name '" +
                         text::quote(names[m], 40) + "' renamed '" + text::quote(unique, 40) + "'");
    names[m] = unique;
    seen.insert(unique);
  }
  if (renamed > kMaxWarnings)
    warnings.push_back(std::to_string(renamed - kMaxWarnings) +
                       " more duplicate marker names were renamed the same way");
}

namespace {

// Per-marker warnings beyond this many are summed up in one line, so a file
// with hundreds of such markers does not bury the other warnings.
constexpr std::size_t kMaxMarkerWarnings = 20;

// Adds "marker NAME" + `what` + the frames + `consequence` for each marker
// whose flags (frames x markers, frame-major) are set somewhere.
void warn_per_marker(Trial& trial, const std::vector<bool>& flags, const std::string& what,
                     const std::string& consequence, const std::string& summary) {
  const std::size_t frames = trial.num_frames(), markers = trial.num_markers();
  std::vector<bool> column(frames);
  std::size_t warned = 0, more = 0;
  for (std::size_t m = 0; m < markers; ++m) {
    bool any = false;
    for (std::size_t f = 0; f < frames; ++f) {
      column[f] = flags[f * markers + m];
      any = any || column[f];
    }
    if (!any) continue;
    if (warned++ >= kMaxMarkerWarnings) {
      ++more;
      continue;
    }
    trial.warnings.push_back("marker " + text::quote(trial.markers[m], 40) + what +
                             describe_frames(trial, column) + consequence);
  }
  if (more > 0) trial.warnings.push_back(std::to_string(more) + " more markers " + summary);
}

std::string frame_label(const Trial& trial, std::size_t f) {
  return f < trial.frame_numbers.size() ? text::format_shortest(trial.frame_numbers[f])
                                        : std::to_string(f + 1);
}

}  // namespace

std::string describe_frames(const Trial& trial, const std::vector<bool>& flags) {
  constexpr std::size_t kMaxRanges = 5;
  std::string ranges;
  std::size_t listed = 0, unlisted = 0, count = 0;
  for (std::size_t f = 0; f < flags.size();) {
    if (!flags[f]) {
      ++f;
      continue;
    }
    std::size_t end = f;
    while (end + 1 < flags.size() && flags[end + 1]) ++end;
    count += end - f + 1;
    if (listed++ < kMaxRanges) {
      if (!ranges.empty()) ranges += ", ";
      ranges += frame_label(trial, f);
      if (end > f) ranges += "-" + frame_label(trial, end);
    } else {
      ++unlisted;
    }
    f = end + 1;
  }
  if (unlisted > 0) ranges += " and " + std::to_string(unlisted) + " more ranges";
  return std::string(listed == 1 && count == 1 ? "frame " : "frames ") + ranges + " (" +
         std::to_string(count) + (count == 1 ? " frame)" : " frames)");
}

void finish_missing(Trial& trial) {
  const std::size_t samples = trial.xyz.size() / 3;
  std::vector<bool> partial(samples, false);
  bool any = false;
  for (std::size_t i = 0; i < samples; ++i) {
    const double* p = &trial.xyz[3 * i];
    const int nans = std::isnan(p[0]) + std::isnan(p[1]) + std::isnan(p[2]);
    partial[i] = nans == 1 || nans == 2;
    any = any || partial[i];
  }
  if (any && samples == trial.num_frames() * trial.num_markers())
    warn_per_marker(trial, partial, ": X, Y, Z only partly present in ",
                    ": read as missing; a fill writes only the missing coordinates and the "
                    "measured ones keep their text",
                    "have X, Y, Z only partly present in some frames (read as missing)");
  normalize_missing(trial);
}

void zero_triplets(Trial& trial, bool as_missing) {
  const std::size_t samples = trial.xyz.size() / 3;
  if (samples != trial.num_frames() * trial.num_markers()) return;
  std::vector<bool> zeros(samples, false);
  bool any = false;
  for (std::size_t i = 0; i < samples; ++i) {
    double* p = &trial.xyz[3 * i];
    if (p[0] != 0 || p[1] != 0 || p[2] != 0) continue;  // NaN compares unequal: not zero
    zeros[i] = any = true;
    if (as_missing) p[0] = p[1] = p[2] = std::numeric_limits<double>::quiet_NaN();
  }
  if (!any) return;
  if (as_missing) {
    warn_per_marker(trial, zeros, " is exactly 0, 0, 0 in ",
                    ": read as missing, as asked; a fill replaces them, and unfilled they stay "
                    "zeros in the file",
                    "are exactly 0, 0, 0 in some frames (read as missing)");
  } else {
    warn_per_marker(trial, zeros, " is exactly 0, 0, 0 in ",
                    ": read as a position; if the exporter wrote zeros for a gap, use "
                    "--zeros-missing",
                    "are exactly 0, 0, 0 in some frames (read as positions; see --zeros-missing)");
  }
}

}  // namespace gapless::reader
