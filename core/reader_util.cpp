#include "reader_util.h"

#include <unordered_map>
#include <unordered_set>

namespace gapless::reader {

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
  for (std::size_t m = 0; m < names.size(); ++m)
    if (names[m].empty()) names[m] = "Unnamed_" + std::to_string(m + 1);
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
      warnings.push_back("marker " + std::to_string(m + 1) + ": duplicate name '" + names[m] +
                         "' renamed '" + unique + "'");
    names[m] = unique;
    seen.insert(unique);
  }
  if (renamed > kMaxWarnings)
    warnings.push_back(std::to_string(renamed - kMaxWarnings) +
                       " more duplicate marker names were renamed the same way");
}

}  // namespace gapless::reader
