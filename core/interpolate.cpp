#include "interpolate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

namespace gapless {
namespace {

const char* kNeedsBothSides = "needs data on both sides";

// Knot positions (frame indices) and values along one axis.
struct Knots {
  std::vector<double> x;
  std::vector<std::vector<double>> y{3};
};

// Knots on each side of the gap: its measured neighbour, then further
// measured samples about `spacing` frames apart (skipping other gaps).
Knots collect_knots(const Trial& t, const Gap& gap, int per_side, int spacing) {
  Knots k;
  std::vector<int> before, after;
  const int frames = static_cast<int>(t.num_frames());
  for (int f = gap.start - 1; f >= 0 && static_cast<int>(before.size()) < per_side;) {
    if (t.missing(f, gap.marker)) {
      --f;
      continue;
    }
    before.push_back(f);
    f -= spacing;
  }
  for (int f = gap.end + 1; f < frames && static_cast<int>(after.size()) < per_side;) {
    if (t.missing(f, gap.marker)) {
      ++f;
      continue;
    }
    after.push_back(f);
    f += spacing;
  }
  std::vector<int> all(before.rbegin(), before.rend());
  all.insert(all.end(), after.begin(), after.end());
  for (int f : all) {
    k.x.push_back(f);
    for (int a = 0; a < 3; ++a) k.y[a].push_back(t.at(f, gap.marker, a));
  }
  return k;
}

// Second derivatives of the not-a-knot cubic spline through (x, y), n >= 4.
Eigen::VectorXd not_a_knot_moments(const std::vector<double>& x, const std::vector<double>& y) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  std::vector<double> h(n - 1);
  for (int i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  for (int i = 1; i + 1 < n; ++i) {
    A(i, i - 1) = h[i - 1];
    A(i, i) = 2 * (h[i - 1] + h[i]);
    A(i, i + 1) = h[i];
    b[i] = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
  }
  // Third derivative continuous across the second and the second-last knots.
  A(0, 0) = h[1];
  A(0, 1) = -(h[0] + h[1]);
  A(0, 2) = h[0];
  A(n - 1, n - 3) = h[n - 2];
  A(n - 1, n - 2) = -(h[n - 3] + h[n - 2]);
  A(n - 1, n - 1) = h[n - 3];
  return A.partialPivLu().solve(b);
}

}  // namespace

std::string fill_linear(const Trial& t, Trial& dst, const Gap& gap) {
  if (gap.at_start || gap.at_end) return kNeedsBothSides;
  const int f0 = gap.start - 1, f1 = gap.end + 1;
  for (int f = gap.start; f <= gap.end; ++f) {
    const double s = static_cast<double>(f - f0) / (f1 - f0);
    for (int a = 0; a < 3; ++a) {
      const double v0 = t.at(f0, gap.marker, a), v1 = t.at(f1, gap.marker, a);
      dst.at(f, gap.marker, a) = v0 + s * (v1 - v0);
    }
  }
  return "";
}

std::string fill_spline(const Trial& t, Trial& dst, const Gap& gap) {
  if (gap.at_start || gap.at_end) return kNeedsBothSides;
  const Knots k = collect_knots(t, gap, kSplineKnotsPerSide, std::max(1, gap.length() / 3));
  const int n = static_cast<int>(k.x.size());
  if (n < 4) {
    if (n == 2) return fill_linear(t, dst, gap);
    // Three knots: the not-a-knot spline is the parabola through them.
    for (int f = gap.start; f <= gap.end; ++f)
      for (int a = 0; a < 3; ++a) {
        double v = 0;
        for (int i = 0; i < 3; ++i) {
          double l = 1;
          for (int j = 0; j < 3; ++j)
            if (j != i) l *= (f - k.x[j]) / (k.x[i] - k.x[j]);
          v += l * k.y[a][i];
        }
        dst.at(f, gap.marker, a) = v;
      }
    return "";
  }
  // The gap lies between the last knot before it and the first after it.
  int i = 0;
  while (k.x[i + 1] < gap.start) ++i;
  const double x0 = k.x[i], x1 = k.x[i + 1], h = x1 - x0;
  for (int a = 0; a < 3; ++a) {
    const Eigen::VectorXd M = not_a_knot_moments(k.x, k.y[a]);
    const double y0 = k.y[a][i], y1 = k.y[a][i + 1];
    for (int f = gap.start; f <= gap.end; ++f) {
      const double l = x1 - f, r = f - x0;
      dst.at(f, gap.marker, a) = M[i] * l * l * l / (6 * h) + M[i + 1] * r * r * r / (6 * h) +
                               (y0 / h - M[i] * h / 6) * l + (y1 / h - M[i + 1] * h / 6) * r;
    }
  }
  for (int f = gap.start; f <= gap.end; ++f)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(dst.at(f, gap.marker, a))) {
        for (int ff = gap.start; ff <= gap.end; ++ff)
          for (int aa = 0; aa < 3; ++aa) dst.at(ff, gap.marker, aa) = std::nan("");
        return "spline is not finite (degenerate knots)";
      }
  return "";
}

}  // namespace gapless
