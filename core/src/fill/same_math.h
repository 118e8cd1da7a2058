// exp and log computed the same way in every build.
//
// The native CLI links glibc's libm and the wasm module Emscripten's musl:
// their exp, log and pow differ in the last bit for about 1 argument in
// 1500 (measured on 2 M random arguments), which was enough to make a
// filled cell or a report's expected error differ between the page and the
// CLI. These use only IEEE additions, multiplications and divisions (no
// fused multiply-add is emitted for either target), so both builds give the
// same bits. Accurate to a few units in the last place.
#pragma once

#include <Eigen/Dense>
#include <functional>

// A function optimised for size in the wasm build (its budget), and kept
// out of line so that the size attribute holds: for code whose time goes to
// the Eigen products it calls (compiled as everywhere else) or to memory.
// GCC (the native build) has no such attribute and needs none.
#if defined(__clang__)
#define GAPLESS_MINSIZE __attribute__((minsize, noinline))
#else
#define GAPLESS_MINSIZE
#endif

namespace gapless {

double same_exp(double x);
double same_log(double x);

// Eigen blocks its matrix products for the cache sizes it finds: natively
// those of the CPU (here 48 KiB, 1 MiB, 508 MiB), in wasm its defaults
// (16 KiB, 512 KiB, 512 KiB). The blocks decide the order of the sums, so
// the two builds' products could differ in the last bit. Called before
// the products (pca, its Gram cache, the suspect-frame check) and at
// start-up, it sets Eigen's defaults in every build, once.
void same_eigen_blocking();

// lower += Z'Z on its lower triangle (d x d, Z n x d), as Eigen's
// selfadjointView<Lower>().rankUpdate(Z.transpose()) adds it, with the same
// bits, and with a heartbeat (gapless/progress.h) between slices of Z's rows: on a
// 120 000-frame trial one such update takes about half a second. Eigen
// adds Z'Z one k-slice of rows at a time, so this runs its update on views
// of the slices it would use itself (SameMath.SlicedRankUpdateIsEigensOwn
// checks it on this Eigen).
void sliced_rank_update(Eigen::MatrixXd* lower, const Eigen::MatrixXd& Z);

// The rows of each of sliced_rank_update's slices of a depth x size Z: the
// k-slices of Eigen's own update.
Eigen::Index rank_slice_rows(Eigen::Index size, Eigen::Index depth);

// The column means and population SDs of an n x d matrix X, and then the
// covariance sums (Z'Z, Z = (X - mean) * diag(scale), whole, both
// triangles), without X at once: rows(Z, first, count) writes X's rows
// [first, first + count) into Z's first rows, in slices of rank_slice_rows
// (two passes for the moments, the column sums and the sums of squares about
// the mean; one for the sums). Each column is summed in row order from its
// first value, as Eigen's scalar reductions (colwise().mean(),
// squaredNorm()) sum a whole matrix, so the bits are those of computing it
// all on X (SameMath.StreamedCovarianceIsTheWholeMatrixs).
using RowsFn = std::function<void(Eigen::MatrixXd& Z, Eigen::Index first, Eigen::Index count)>;
void streamed_moments(Eigen::Index n, Eigen::Index d, const RowsFn& rows, Eigen::VectorXd* mean,
                      Eigen::VectorXd* sd);
void streamed_gram(Eigen::Index n, Eigen::Index d, const RowsFn& rows,
                   const Eigen::VectorXd& mean, const Eigen::VectorXd& scale,
                   Eigen::MatrixXd* cov);

}  // namespace gapless
