#include "gaps.h"

namespace gapless {

std::vector<Gap> find_gaps(const Trial& trial) {
  std::vector<Gap> gaps;
  const int frames = static_cast<int>(trial.num_frames());
  const int markers = static_cast<int>(trial.num_markers());
  for (int m = 0; m < markers; ++m) {
    int f = 0;
    while (f < frames) {
      if (!trial.missing(f, m)) {
        ++f;
        continue;
      }
      Gap gap;
      gap.marker = m;
      gap.start = f;
      while (f < frames && trial.missing(f, m)) ++f;
      gap.end = f - 1;
      gap.at_start = gap.start == 0;
      gap.at_end = gap.end == frames - 1;
      gaps.push_back(gap);
    }
  }
  return gaps;
}

double missing_fraction(const Trial& trial) {
  const std::size_t frames = trial.num_frames(), markers = trial.num_markers();
  if (frames == 0 || markers == 0) return 0.0;
  std::size_t missing = 0;
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t m = 0; m < markers; ++m) missing += trial.missing(f, m);
  return static_cast<double>(missing) / static_cast<double>(frames * markers);
}

}  // namespace gapless
