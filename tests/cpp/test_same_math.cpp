// same_exp and same_log (core/src/fill/same_math.h): the exp and log that the
// native and the wasm build compute alike. Here, natively: they agree with
// glibc's to a few units in the last place and keep exp's and log's special
// values. That both builds give the same bits is checked where it matters,
// by the wasm tests (page = CLI, byte for byte, tests/js/wasm.test.js). And
// the sliced rank update gives Eigen's own bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "fill/same_math.h"

namespace gapless {
namespace {

// Distance in units in the last place between two finite doubles of one sign.
std::int64_t ulps(double a, double b) {
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, 8);
  std::memcpy(&ib, &b, 8);
  return ia > ib ? ia - ib : ib - ia;
}

TEST(SameMath, ExpIsWithinFourUlpsOfTheLibraryOverItsRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-708.0, 709.0), narrow(-2.0, 2.0);
  std::int64_t worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? wide(rng) : narrow(rng);
    worst = std::max(worst, ulps(same_exp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 4);
  // the weights pca computes: exp(-d^2 / (2 sigma^2)) for d up to 5 sigma
  for (double d = 0; d <= 1000; d += 0.37) {
    const double x = -d * d / (2 * 200.0 * 200.0);
    EXPECT_LE(ulps(same_exp(x), std::exp(x)), 4) << x;
  }
}

TEST(SameMath, ExpKeepsItsExactAndSpecialValues) {
  EXPECT_EQ(same_exp(0.0), 1.0);
  EXPECT_EQ(same_exp(-0.0), 1.0);
  EXPECT_EQ(same_exp(1000.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(same_exp(-1000.0), 0.0);
  EXPECT_TRUE(std::isnan(same_exp(std::nan(""))));
  // into the subnormal range, still close to the library
  const double tiny = same_exp(-740.0);
  EXPECT_GT(tiny, 0.0);
  EXPECT_NEAR(tiny / std::exp(-740.0), 1.0, 1e-6);
  EXPECT_GT(same_exp(709.7), 1e308);
  // the two scaled branches, near overflow and into the subnormal range
  for (double x = 709.44; x < 709.78; x += 0.0031)
    EXPECT_LE(ulps(same_exp(x), std::exp(x)), 4) << x;
  for (double x = -745.1; x < -708.4; x += 0.0517) {
    const double e = same_exp(x), ref = std::exp(x);
    // subnormal results have fewer bits: compare to their own last place
    EXPECT_LE(std::fabs(e - ref), 4 * std::max(std::ldexp(std::fabs(ref), -52),
                                               std::numeric_limits<double>::denorm_min()))
        << x;
  }
}

TEST(SameMath, LogIsWithinFourUlpsOfTheLibraryAndInvertsExp) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> expo(-300.0, 300.0), near1(0.5, 2.0);
  std::int64_t worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? std::pow(10.0, expo(rng)) : near1(rng);
    const double l = same_log(x), ref = std::log(x);
    // near x = 1 the log is tiny and of either sign: compare absolutely there
    if (std::fabs(ref) < 1e-3)
      EXPECT_NEAR(l, ref, 4e-16 * std::fabs(ref) + 1e-19) << x;
    else
      worst = std::max(worst, ulps(l, ref));
  }
  EXPECT_LE(worst, 4);
  for (int n = 1; n <= 2000; ++n) EXPECT_NEAR(same_exp(same_log(n)), n, 1e-13 * n) << n;
}

TEST(SameMath, LogKeepsItsExactAndSpecialValues) {
  EXPECT_EQ(same_log(1.0), 0.0);
  EXPECT_EQ(same_log(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(same_log(-1.0)));
  EXPECT_TRUE(std::isnan(same_log(std::nan(""))));
  EXPECT_EQ(same_log(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_NEAR(same_log(std::numeric_limits<double>::denorm_min()), -744.4400719213812, 1e-12);
  EXPECT_NEAR(same_log(2.0), 0.69314718055994531, 1e-16);
}

TEST(SameMath, SlicedRankUpdateIsEigensOwn) {
  // sliced_rank_update runs Eigen's rank update on the k-slices Eigen would
  // use for the whole matrix: the same bits, for the shapes the fills see
  // (a few to 60 markers, from tens of frames to a long trial).
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0, 1);
  for (int d : {9, 33, 111, 180})
    for (int n : {20, 409, 4300, 50000}) {
      Eigen::MatrixXd Z(n, d);
      for (int c = 0; c < d; ++c)
        for (int r = 0; r < n; ++r) Z(r, c) = n01(rng) * (1 + c % 7) + 0.01 * r;
      Eigen::MatrixXd whole = Eigen::MatrixXd::Zero(d, d), sliced = whole;
      whole.selfadjointView<Eigen::Lower>().rankUpdate(Z.transpose());
      sliced_rank_update(&sliced, Z);
      for (int i = 0; i < d; ++i)
        for (int j = 0; j <= i; ++j)
          ASSERT_EQ(std::memcmp(&whole(i, j), &sliced(i, j), sizeof(double)), 0)
              << d << " x " << n << " at " << i << "," << j;
    }
}

TEST(SameMath, StreamedCovarianceIsTheWholeMatrixs) {
#ifndef EIGEN_DONT_VECTORIZE
  // Eigen's SIMD reductions sum in another order (-DGAPLESS_SAME_AS_WASM=OFF):
  // such a build is not the page's bit for bit anyway.
  GTEST_SKIP() << "Eigen's vectorised reductions";
#endif
  // streamed_moments and streamed_gram (the PCA's covariance without its n x d
  // matrix) against
  // what run_job computed on the whole matrix: colwise().mean(), the centring,
  // squaredNorm() for the SD, the scaling and sliced_rank_update. The same
  // bits, for shapes around the slice length and the fills' shapes, with
  // columns of very different scales and offsets (rounding shows).
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0, 1);
  for (int d : {3, 33, 180})
    for (int n : {1, 2, 17, 255, 256, 257, 4300, 50001}) {
      SCOPED_TRACE(std::to_string(d) + " x " + std::to_string(n));
      Eigen::MatrixXd X(n, d);
      for (int c = 0; c < d; ++c)
        for (int r = 0; r < n; ++r)
          X(r, c) = 1000.0 * (c % 5) + n01(rng) * (1 + c % 7) * 0.37 + 1e-3 * r;
      auto scale_of = [](const Eigen::VectorXd& sd) {
        Eigen::VectorXd s(sd.size());
        for (Eigen::Index c = 0; c < sd.size(); ++c) s[c] = 0.3 / (sd[c] > 0 ? sd[c] : 1.0);
        return s;
      };
      // The whole-matrix way.
      Eigen::MatrixXd N = X;
      const Eigen::VectorXd mean = N.colwise().mean();
      N.rowwise() -= mean.transpose();
      Eigen::VectorXd sd(d);
      for (int c = 0; c < d; ++c) sd[c] = std::sqrt(N.col(c).squaredNorm() / static_cast<double>(n));
      const Eigen::VectorXd scale = scale_of(sd);
      N = N * scale.asDiagonal();
      Eigen::MatrixXd whole = Eigen::MatrixXd::Zero(d, d);
      sliced_rank_update(&whole, N);
      whole = whole.selfadjointView<Eigen::Lower>();
      // Streamed.
      Eigen::VectorXd streamed_mean, streamed_sd;
      Eigen::MatrixXd streamed;
      int calls = 0;
      const RowsFn rows = [&](Eigen::MatrixXd& Z, Eigen::Index first, Eigen::Index count) {
        ++calls;
        Z.topRows(count) = X.middleRows(first, count);
      };
      streamed_moments(n, d, rows, &streamed_mean, &streamed_sd);
      EXPECT_EQ(std::memcmp(sd.data(), streamed_sd.data(), d * sizeof(double)), 0);
      streamed_gram(n, d, rows, streamed_mean, scale_of(streamed_sd), &streamed);
      ASSERT_EQ(streamed_mean.size(), d);
      ASSERT_EQ(streamed.rows(), d);
      EXPECT_EQ(std::memcmp(mean.data(), streamed_mean.data(), d * sizeof(double)), 0);
      for (int i = 0; i < d; ++i)
        for (int j = 0; j < d; ++j)
          ASSERT_EQ(std::memcmp(&whole(i, j), &streamed(i, j), sizeof(double)), 0)
              << "at " << i << "," << j << ": " << whole(i, j) << " vs " << streamed(i, j);
      // Never the whole matrix at once on a long one: several slices, three passes.
      const Eigen::Index slice = rank_slice_rows(d, n);
      EXPECT_EQ(calls, 3 * ((n + std::min<Eigen::Index>(n, slice) - 1) / std::min<Eigen::Index>(n, slice)));
      if (n == 50001) EXPECT_GT(calls, 3);
    }
}

}  // namespace
}  // namespace gapless
