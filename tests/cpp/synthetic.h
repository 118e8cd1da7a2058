// Small generated trials for unit tests: markers driven by a few shared
// latent motions (as body segments are), so PCA has coordination to exploit.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gapless/trial.h"

namespace gapless::testing {

inline Trial synthetic_trial(int frames, int markers, unsigned seed = 1, double noise = 0.05) {
  Trial t;
  t.rate = 100;
  t.units = "mm";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> n(0, noise);
  for (int m = 0; m < markers; ++m) t.markers.push_back("M" + std::to_string(m + 1));
  // Each marker: a base position (within ~0.3 m, so neighbours lie within the
  // PCA weights' sigma of 200 mm, as on a body segment) plus a mix of 3 latent
  // oscillations with marker-specific loadings.
  std::vector<double> base(markers * 3), load(markers * 3 * 3);
  for (auto& b : base) b = 150 * u(rng);
  for (auto& l : load) l = 40 * u(rng);
  t.xyz.resize(static_cast<size_t>(frames) * markers * 3);
  for (int f = 0; f < frames; ++f) {
    t.frame_numbers.push_back(f + 1);
    t.times.push_back(f / t.rate);
    const double s = f / t.rate;
    const double lat[3] = {std::sin(2 * M_PI * 0.7 * s), std::cos(2 * M_PI * 0.31 * s),
                           std::sin(2 * M_PI * 1.3 * s + 0.5)};
    for (int m = 0; m < markers; ++m)
      for (int a = 0; a < 3; ++a) {
        double v = base[m * 3 + a] + 20 * s;  // slow drift shared by all markers
        for (int k = 0; k < 3; ++k) v += load[(m * 3 + a) * 3 + k] * lat[k];
        t.at(f, m, a) = v + n(rng);
      }
  }
  return t;
}

inline void punch(Trial& t, int marker, int first, int last) {
  for (int f = first; f <= last; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, marker, a) = std::numeric_limits<double>::quiet_NaN();
}

// Euclidean errors of `filled` against `truth` over one marker's frames.
inline std::vector<double> errors(const Trial& filled, const Trial& truth, int marker, int first,
                                  int last) {
  std::vector<double> e;
  for (int f = first; f <= last; ++f) {
    double e2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = filled.at(f, marker, a) - truth.at(f, marker, a);
      e2 += d * d;
    }
    e.push_back(std::sqrt(e2));
  }
  return e;
}

// Largest Euclidean error of `filled` against `truth` over one marker's frames.
inline double max_error(const Trial& filled, const Trial& truth, int marker, int first, int last) {
  double worst = 0;
  for (double e : errors(filled, truth, marker, first, last)) worst = std::max(worst, e);
  return worst;
}

// Mean Euclidean error of `filled` against `truth` over one marker's frames.
inline double mean_error(const Trial& filled, const Trial& truth, int marker, int first, int last) {
  double sum = 0;
  for (double e : errors(filled, truth, marker, first, last)) sum += e;
  return sum / (last - first + 1);
}

}  // namespace gapless::testing
