#include "interpolate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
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
// Knots stay inside the gap's own trial: `starts` are the first frames of
// the training trials joined after the target (fill_trained).
Knots collect_knots(const Trial& t, const Gap& gap, int per_side, int spacing,
                    const std::vector<int>& starts) {
  Knots k;
  std::vector<int> before, after;
  int first = 0, frames = static_cast<int>(t.num_frames());
  for (int s : starts) {
    if (s <= gap.start) first = std::max(first, s);
    if (s > gap.end) frames = std::min(frames, s);
  }
  for (int f = gap.start - 1; f >= first && static_cast<int>(before.size()) < per_side;) {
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

std::string fill_spline(const Trial& t, Trial& dst, const Gap& gap,
                        const std::vector<int>& trial_starts) {
  if (gap.at_start || gap.at_end) return kNeedsBothSides;
  const Knots k =
      collect_knots(t, gap, kSplineKnotsPerSide, std::max(1, gap.length() / 3), trial_starts);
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

BlendBounds blend_bounds(const std::vector<Gap>& gaps, std::size_t i,
                         const std::vector<int>& trial_starts) {
  const Gap& g = gaps[i];
  BlendBounds b;
  for (std::size_t k = i; k-- > 0 && gaps[k].marker == g.marker;)
    if (gaps[k].end < g.start) {
      b.lo = gaps[k].end + 1;
      break;
    }
  for (std::size_t k = i + 1; k < gaps.size() && gaps[k].marker == g.marker; ++k)
    if (gaps[k].start > g.end) {
      b.hi = gaps[k].start - 1;
      break;
    }
  for (int s : trial_starts) {
    if (s <= g.start) b.lo = std::max(b.lo, s);
    if (s > g.end) b.hi = std::min(b.hi, s - 1);
  }
  return b;
}

void blend_borders(const Trial& src, Trial& dst, const Gap& gap, BlendBounds bounds) {
  const int m = gap.marker, s = gap.start, e = gap.end, len = gap.length();
  for (int f = s; f <= e; ++f)
    if (dst.missing(f, m)) return;
  const int frames = static_cast<int>(src.num_frames());
  // Offset at a border: measured neighbour `b` minus the fill stepped out
  // from its edge sample `g` by one frame. The step is the mean of the
  // fill's last one (g from the next sample inward, `g2`) and the measured
  // one beyond (`b2` to `b`): a step from one side alone misses the motion's
  // acceleration (half a * dt^2: some 20 mm for a foot at 50 Hz, an offset
  // that the ramp then spreads over the gap), the mean of the two does not.
  // From the fill alone where `b2` is not measured. A gap of 1 frame takes
  // no step (between two measured neighbours it becomes their midpoint).
  auto measured = [&](int f) {
    return f >= bounds.lo && f <= bounds.hi && f >= 0 && f < frames && !src.missing(f, m);
  };
  auto offset = [&](int b, int g, int g2, int b2, double* out) {
    if (!measured(b)) return false;
    const bool outer = len >= 2 && measured(b2);
    for (int a = 0; a < 3; ++a) {
      const double inner = len >= 2 ? dst.at(g, m, a) - dst.at(g2, m, a) : 0.0;
      const double step =
          outer ? 0.5 * (inner + (src.at(b2, m, a) - src.at(b, m, a))) : inner;
      out[a] = src.at(b, m, a) - (dst.at(g, m, a) + step);
    }
    return true;
  };
  // How far that step-out misses where the truth is known: the same offset
  // computed on the measured side, a measured sample `x` against the one
  // beside it stepped out by the mean of its two neighbouring steps, over
  // the kBlendMissFrames frames next to the border (`dir`: -1 going back from
  // the start, +1 on from the end). Its mean square is the uncertainty of the
  // offset: at 100 Hz and up a fraction of a millimetre (noise), at a low
  // rate in a fast motion as large as a model's offset or larger (the
  // step-out errs as jerk * dt^3: 17 mm third differences for a runner's hip
  // at 25 Hz). No measured frames for it: no uncertainty known, 0.
  auto miss = [&](int b, int dir) {
    double sum = 0;
    int n = 0;
    for (int j = 0; j < kBlendMissFrames; ++j) {
      const int x = b + dir * (2 + j);  // the inner steps' frames x - dir, x - 2 dir
      bool ok = true;
      for (int d = -2; d <= 1; ++d) ok = ok && measured(x + d * dir);
      if (!ok) break;
      for (int a = 0; a < 3; ++a) {
        const double in1 = src.at(x - dir, m, a), in2 = src.at(x - 2 * dir, m, a);
        const double v = src.at(x, m, a), out = src.at(x + dir, m, a);
        const double r = v - (in1 + 0.5 * ((in1 - in2) + (out - v)));
        sum += r * r;
      }
      ++n;
    }
    return n > 0 ? sum / n : 0.0;
  };
  // An offset within twice its uncertainty is mostly that uncertainty: it is
  // shrunk by (|o|^2 - kBlendMissSigmas^2 miss) / |o|^2, at least 0 (the
  // positive-part shrinkage of a noisy estimate). On accuracy section 7,
  // constraintTest (running) at 25 Hz: local 13.3 mm blended, 1.45 unblended,
  // 3.35 with this; at most 0.13 mm worse than a full blend on the other
  // trials and rates, and on section 3 (real gap patterns, 100-250 Hz)
  // 0.04 mm better.
  auto shrink = [&](double* o, int b, int dir) {
    const double oo = o[0] * o[0] + o[1] * o[1] + o[2] * o[2];
    const double k =
        oo > 0 ? std::max(0.0, oo - kBlendMissSigmas * kBlendMissSigmas * miss(b, dir)) / oo : 0.0;
    for (int a = 0; a < 3; ++a) o[a] *= k;
  };
  double o0[3], o1[3];
  const bool has0 = !gap.at_start && offset(s - 1, s, s + 1, s - 2, o0);
  const bool has1 = !gap.at_end && offset(e + 1, e, e - 1, e + 2, o1);
  if (!has0 && !has1) return;
  if (has0) shrink(o0, s - 1, -1);
  if (has1) shrink(o1, e + 1, +1);
  const int decay = std::max(
      1, std::min(len, src.rate > 0 ? static_cast<int>(std::lround(kBlendDecaySeconds * src.rate))
                                    : 20));
  for (int f = s; f <= e; ++f) {
    for (int a = 0; a < 3; ++a) {
      double c;
      if (has0 && has1) {
        const double w = double(f - s + 1) / (len + 1);
        c = (1 - w) * o0[a] + w * o1[a];
      } else if (has0) {
        const int k = f - s;  // frames into the gap
        c = k < decay ? o0[a] * (1.0 - double(k) / decay) : 0.0;
      } else {
        const int k = e - f;
        c = k < decay ? o1[a] * (1.0 - double(k) / decay) : 0.0;
      }
      dst.at(f, m, a) += c;
    }
  }
}

}  // namespace gapless
