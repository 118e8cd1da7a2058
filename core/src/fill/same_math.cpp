#include "same_math.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "gapless/progress.h"

namespace gapless {
namespace {

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^21 (32 significant
// bits), and the rest.
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;

// 2^k for a normal k (-1022 <= k <= 1023), built from its bits: exact.
double pow2(int k) {
  const std::uint64_t bits = static_cast<std::uint64_t>(k + 1023) << 52;
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

}  // namespace

double same_exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.1332191019412) return 0.0;
  // x = k ln2 + r, |r| <= ln2 / 2 (Cody and Waite's reduction).
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // e^r by its Taylor series to r^14 / 14! (< 1e-17 relative for |r| <= 0.35),
  // Horner's scheme from the smallest term.
  double p = 1.0;
  for (int i = 14; i >= 1; --i) p = 1.0 + p * r / i;
  // p * 2^k: exact scalings, of which only a last one into the subnormal
  // range rounds (once: p * 2^(n + 54) is still normal, n >= -1075 here).
  const int n = static_cast<int>(k);
  if (n > 1023) return p * pow2(1023) * pow2(n - 1023);
  if (n < -1022) return p * pow2(n + 54) * pow2(-54);
  return p * pow2(n);
}

double same_log(double x) {
  if (std::isnan(x) || x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  // x = m 2^e with m in [sqrt(1/2), sqrt(2)); frexp is exact.
  int e;
  double m = std::frexp(x, &e);
  if (m < 0.70710678118654752440) {
    m *= 2;
    --e;
  }
  // log m = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.172: the series
  // 2 (s + s^3/3 + ... + s^23/23), Horner's scheme in s^2.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double q = 1.0 / 23.0;
  for (int i = 21; i >= 1; i -= 2) q = q * s2 + 1.0 / i;
  return e * kLn2Hi + (2.0 * s * q + e * kLn2Lo);
}

void same_eigen_blocking() {
  static const bool set = [] {
    Eigen::setCpuCacheSizes(16 * 1024, 512 * 1024, 512 * 1024);
    return true;
  }();
  (void)set;
}

// The rows of one k-slice of Eigen's rank update of a depth x size matrix:
// the blocking its triangular product (general_matrix_matrix_triangular_
// product, which rankUpdate runs) computes for itself.
Eigen::Index rank_slice_rows(Eigen::Index size, Eigen::Index depth) {
  same_eigen_blocking();
  Eigen::internal::gemm_blocking_space<Eigen::ColMajor, double, double, Eigen::Dynamic,
                                       Eigen::Dynamic, Eigen::Dynamic>
      blocking(size, size, depth, 1, false);
  return std::max<Eigen::Index>(1, blocking.kc());
}

namespace {

// lower += Z'Z over Z's first `rows` rows: one slice of sliced_rank_update,
// on the same expression (one instantiation of Eigen's product).
void add_rank_slice(Eigen::MatrixXd* lower, const Eigen::MatrixXd& Z, Eigen::Index first,
                    Eigen::Index rows) {
  lower->selfadjointView<Eigen::Lower>().rankUpdate(Z.middleRows(first, rows).transpose());
  heartbeat();
}

// Runs `each(Z, first row, rows)` over X's slices, Z holding the slice.
template <class Each>
void over_slices(Eigen::Index n, Eigen::Index d, const RowsFn& rows, const Each& each) {
  const Eigen::Index slice = std::max<Eigen::Index>(1, std::min(n, rank_slice_rows(d, n)));
  Eigen::MatrixXd Z(slice, d);
  for (Eigen::Index r0 = 0; r0 < n; r0 += slice) {
    const Eigen::Index k = std::min(slice, n - r0);
    rows(Z, r0, k);
    each(Z, r0, k);
  }
  heartbeat();
}

}  // namespace

GAPLESS_MINSIZE void streamed_moments(Eigen::Index n, Eigen::Index d, const RowsFn& rows,
                                      Eigen::VectorXd* mean, Eigen::VectorXd* sd) {
  using Eigen::Index;
  // Per column, its values (then their squares about the mean) added in row
  // order, X's first row starting the sum; plain loops, the same operations
  // as Eigen's scalar paths.
  Eigen::VectorXd acc(d);
  for (int pass = 0; pass < 2; ++pass) {
    over_slices(n, d, rows, [&](Eigen::MatrixXd& Z, Index r0, Index k) {
      for (Index c = 0; c < d; ++c) {
        const double* z = Z.col(c).data();
        const double m = pass == 0 ? 0.0 : (*mean)[c];
        Index r = 0;
        double s;
        if (r0 == 0) {
          const double v = z[0] - m;
          s = pass == 0 ? z[0] : v * v;
          r = 1;
        } else {
          s = acc[c];
        }
        if (pass == 0)
          for (; r < k; ++r) s += z[r];
        else
          for (; r < k; ++r) {
            const double v = z[r] - m;
            s += v * v;
          }
        acc[c] = s;
      }
    });
    if (pass == 0) *mean = acc / static_cast<double>(n);
  }
  sd->resize(d);
  for (Index c = 0; c < d; ++c) (*sd)[c] = std::sqrt(acc[c] / static_cast<double>(n));
}

GAPLESS_MINSIZE void streamed_gram(Eigen::Index n, Eigen::Index d, const RowsFn& rows,
                                   const Eigen::VectorXd& mean, const Eigen::VectorXd& scale,
                                   Eigen::MatrixXd* cov) {
  *cov = Eigen::MatrixXd::Zero(d, d);
  over_slices(n, d, rows, [&](Eigen::MatrixXd& Z, Eigen::Index, Eigen::Index k) {
    for (Eigen::Index c = 0; c < d; ++c) {
      double* z = Z.col(c).data();
      for (Eigen::Index r = 0; r < k; ++r) z[r] = (z[r] - mean[c]) * scale[c];
    }
    add_rank_slice(cov, Z, 0, k);
  });
  *cov = cov->selfadjointView<Eigen::Lower>();
}

void sliced_rank_update(Eigen::MatrixXd* lower, const Eigen::MatrixXd& Z) {
  const Eigen::Index n = Z.rows(), rows = rank_slice_rows(Z.cols(), n);
  for (Eigen::Index r0 = 0; r0 < n; r0 += rows) add_rank_slice(lower, Z, r0, std::min(rows, n - r0));
}

namespace {
// Also at start-up, before any thread runs a product (the CLI's --jobs):
// the calls before the products then only find it done.
const bool kBlockingAtStart = (same_eigen_blocking(), true);
}  // namespace

}  // namespace gapless
