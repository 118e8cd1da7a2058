// PCA gap filling after Federolf (2013) and Gløersen & Federolf (2016).
//
// One reconstruction ("job") takes a set of marker columns, the markers among
// them to reconstruct (their columns are zeroed), the frames to train on (all
// columns present) and the frames to reconstruct. It works on the d x d
// covariance of the training frames: PC_zeros comes from the same covariance
// with the reconstructed columns' rows and columns zeroed, so one covariance
// serves both PCAs and nothing n x n is ever formed.
#include "pca_fill.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "gapless/progress.h"
#include "gram_cache.h"
#include "same_math.h"

namespace gapless {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A marker is reconstructed from at least this many other markers (three
// markers fix a rigid segment).
constexpr int kMinOtherMarkers = 3;
// A column SD below this share of the job's largest is rounding (see run_job).
constexpr double kConstantSd = 1e-9;
// Eigenvalues below this share of the largest are rounding (see run_job).
constexpr double kRankTolerance = 1e-10;
// Frames in which every marker of a reconstruction is measured, at least.
constexpr int kMinTrainingFrames = 10;
// A PCA's training matrix up to this size is gathered from the trial in one
// pass and held whole (the fastest); a larger one is gathered slice by
// slice, each time it is read (same_math.h). The same bits either way.
constexpr size_t kWholeMatrixBytes = size_t{32} << 20;
// Memory for the shared per-pattern sums of R2 (beyond it: direct passes).
constexpr size_t kGramCacheBytes = size_t{256} << 20;

struct Prepared {
  int frames = 0, markers = 0;
  std::vector<char> present;   // frames * markers
  std::vector<int> gapped;     // markers with a gap but measured somewhere
  std::vector<int> complete;   // markers measured in every frame
  std::vector<char> never;     // per marker: never measured
  std::vector<double> centre;  // frames * 3: mean of the complete markers
  std::vector<double> dist;    // gapped.size() * markers: mean distances
  bool ok(int f, int m) const { return present[static_cast<size_t>(f) * markers + m] != 0; }
};

// Mean Euclidean distance from each gapped marker to every marker over the
// frames where both are measured (NaN if never together); computed once.
void compute_distances(const Trial& t, Prepared& p, int only_marker) {
  p.dist.assign(p.gapped.size() * p.markers, kNaN);
  const double* xyz = t.xyz.data();
  for (size_t gi = 0; gi < p.gapped.size(); ++gi) {
    const int g = p.gapped[gi];
    if (only_marker >= 0 && g != only_marker) continue;
    heartbeat();
    std::vector<double> sum(p.markers, 0.0), count(p.markers, 0.0);
    for (int f = 0; f < p.frames; ++f) {
      if (!p.ok(f, g)) continue;
      const double* row = xyz + static_cast<size_t>(f) * p.markers * 3;
      const char* ok = &p.present[static_cast<size_t>(f) * p.markers];
      const double gx = row[3 * g], gy = row[3 * g + 1], gz = row[3 * g + 2];
      // Branch-free so the compiler can vectorise; missing markers hold NaN
      // and are masked out by the select.
      for (int m = 0; m < p.markers; ++m) {
        const double dx = row[3 * m] - gx, dy = row[3 * m + 1] - gy, dz = row[3 * m + 2] - gz;
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        sum[m] += ok[m] ? dist : 0.0;
        count[m] += ok[m] ? 1.0 : 0.0;
      }
    }
    for (int m = 0; m < p.markers; ++m)
      if (count[m] > 0) p.dist[gi * p.markers + m] = sum[m] / count[m];
  }
}

Prepared prepare(const Trial& t, FillReport& report, int only_marker) {
  Prepared p;
  p.frames = static_cast<int>(t.num_frames());
  p.markers = static_cast<int>(t.num_markers());
  p.present.assign(static_cast<size_t>(p.frames) * p.markers, 0);
  p.never.assign(p.markers, 0);
  std::vector<int> measured_in(p.markers, 0);
  for (int f = 0; f < p.frames; ++f) {  // in memory order
    if (f % 16384 == 0) heartbeat();
    for (int m = 0; m < p.markers; ++m) {
      const bool ok = !t.missing(f, m);
      p.present[static_cast<size_t>(f) * p.markers + m] = ok;
      measured_in[m] += ok;
    }
  }
  for (int m = 0; m < p.markers; ++m) {
    const int measured = measured_in[m];
    if (measured == p.frames)
      p.complete.push_back(m);
    else if (measured == 0)
      p.never[m] = 1;
    else
      p.gapped.push_back(m);
  }
  p.centre.assign(static_cast<size_t>(p.frames) * 3, 0.0);
  if (p.complete.empty()) {
    report.warnings.push_back(
        "no marker is measured in every frame: each PCA centres on the markers it uses");
  } else {
    for (int f = 0; f < p.frames; ++f)
      for (int a = 0; a < 3; ++a) {
        double s = 0;
        for (int m : p.complete) s += t.at(f, m, a);
        p.centre[f * 3 + a] = s / static_cast<double>(p.complete.size());
      }
  }
  compute_distances(t, p, only_marker);  // beats per gapped marker
  return p;
}

struct Job {
  std::vector<int> columns;    // markers whose coordinates form the posture vector
  std::vector<char> target;    // per column marker: reconstruct it (zeroed)
  std::vector<double> weight;  // per column marker
  std::vector<int> train;      // frames with every column measured
  std::vector<int> frames;     // frames to reconstruct
  int fixed_pcs = 0;           // > 0: keep this many PCs (pca2013)
};

// Number of leading singular values whose cumulative sum reaches `share`.
int pcs_for_share(const VectorXd& eigenvalues_desc, double share) {
  VectorXd sv = eigenvalues_desc.cwiseMax(0.0).cwiseSqrt();
  const double total = sv.sum();
  if (!(total > 0)) return 1;
  double cum = 0;
  for (Index i = 0; i < sv.size(); ++i) {
    cum += sv[i];
    if (cum >= share * total) return static_cast<int>(i) + 1;
  }
  return static_cast<int>(sv.size());
}

// Eigen returns eigenvalues ascending; PCA wants them descending.
void sorted_eigen(const MatrixXd& cov, VectorXd& values, MatrixXd& vectors) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(cov);
  values = es.eigenvalues().reverse();
  vectors = es.eigenvectors().rowwise().reverse();
}

void fix_signs(MatrixXd& png, MatrixXd& pz, Signs signs) {
  auto max_abs_positive = [](MatrixXd& pc) {
    for (Index j = 0; j < pc.cols(); ++j) {
      Index i;
      pc.col(j).cwiseAbs().maxCoeff(&i);
      if (pc(i, j) < 0) pc.col(j) *= -1.0;
    }
  };
  max_abs_positive(png);
  if (signs == Signs::MaxAbsPositive) {
    max_abs_positive(pz);
    return;
  }
  for (Index j = 0; j < pz.cols(); ++j)
    if (pz.col(j).dot(png.col(j)) < 0) pz.col(j) *= -1.0;
}

// Ridge solver (local's default): folds of blocked cross-validation, and the
// penalty grid, alpha = 10^-6 .. 10^1 in half decades, relative to the mean
// per-frame variance of a predictor column (lambda = alpha * that * frames).
// Literals, not pow(10, x): pow is not correctly rounded, and the native and
// the wasm libm could differ in the last bit.
constexpr int kRidgeFolds = 5;
constexpr int kRidgeAlphas = 15;
constexpr double kRidgeAlpha[kRidgeAlphas] = {
    1e-6, 3.1622776601683795e-6, 1e-5, 3.1622776601683795e-5, 1e-4, 3.1622776601683795e-4,
    1e-3, 3.1622776601683795e-3, 1e-2, 3.1622776601683795e-2, 1e-1, 3.1622776601683795e-1,
    1.0,  3.1622776601683795,    10.0};

double ridge_alpha(int i) { return kRidgeAlpha[i]; }

// The length of the longest run of consecutive frames in `frames` (ascending).
Index longest_run(const std::vector<int>& frames) {
  Index best = 0, run = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    run = i > 0 && frames[i] == frames[i - 1] + 1 ? run + 1 : 1;
    best = std::max(best, run);
  }
  return best;
}

// The d x g map of the ridge solver: the target columns (normalised,
// weighted) regressed on the other columns, B's predictor rows the
// coefficients and its target rows zero. `gram`: the job's d x d sums of
// products of the scaled, centred training rows (n of them); `blocks`: the
// rows (scaled, centred the same way) of contiguous blocks of `block`
// training frames each. Each block is predicted from a fit on every other
// training frame (with its own intercept, unpenalised), the error summed in
// file units (`scale` undone) over blocks and target columns; the penalty with
// the least error is refitted on all training frames. Ties go to the larger
// penalty.
//
// A block much shorter than the predictors are many is left out exactly
// through the full fit (the block-deletion identity of penalised least
// squares: error = (I - H_bb)^-1 times the full fit's residuals, H the hat
// matrix; the intercept's share of H is 1/n since the columns are centred);
// a longer one by its own eigendecomposition of the other frames' sums.
GAPLESS_MINSIZE MatrixXd ridge_map(const MatrixXd& gram, Index n, const MatrixXd& blocks, Index block,
                   const std::vector<Index>& target_cols, const VectorXd& scale) {
  const Index d = gram.rows(), g = static_cast<Index>(target_cols.size());
  std::vector<char> is_target(d, 0);
  for (Index c : target_cols) is_target[c] = 1;
  std::vector<Index> pred;
  for (Index c = 0; c < d; ++c)
    if (!is_target[c]) pred.push_back(c);
  const Index np = static_cast<Index>(pred.size());
  MatrixXd B = MatrixXd::Zero(d, g);
  if (np == 0) return B;
  const MatrixXd Gpp = gram(pred, pred), Gpt = gram(pred, target_cols);
  const double unit = Gpp.trace() / (static_cast<double>(n) * np);
  if (!(unit > 0)) return B;  // no predictor varies: the targets' mean
  const auto lambda_of = [&](int a) { return ridge_alpha(a) * unit * static_cast<double>(n); };
  VectorXd inv_scale_t(g);
  for (Index i = 0; i < g; ++i) inv_scale_t[i] = 1.0 / scale[target_cols[i]];

  const Eigen::SelfAdjointEigenSolver<MatrixXd> full(Gpp);
  const VectorXd ev = full.eigenvalues().cwiseMax(0.0);
  const MatrixXd& V = full.eigenvectors();
  const MatrixXd VtG = V.transpose() * Gpt;

  VectorXd err = VectorXd::Zero(kRidgeAlphas);
  const Index folds = blocks.rows() / block;
  const bool through_full_fit = 2 * block <= np;
  for (Index k = 0; k < folds; ++k) {
    heartbeat();
    const auto rows = blocks.middleRows(k * block, block);
    const MatrixXd Xp = rows(Eigen::all, pred), Yt = rows(Eigen::all, target_cols);
    if (through_full_fit) {
      const MatrixXd XV = Xp * V;
      for (int a = 0; a < kRidgeAlphas; ++a) {
        const VectorXd shrink = (ev.array() + lambda_of(a)).inverse();
        const MatrixXd XVs = XV * shrink.asDiagonal();
        MatrixXd I_H = -(XVs * XV.transpose());
        I_H.array() -= 1.0 / static_cast<double>(n);
        I_H.diagonal().array() += 1.0;
        const MatrixXd residual = Yt - XVs * VtG;
        const MatrixXd left_out = I_H.ldlt().solve(residual);
        err[a] += (left_out * inv_scale_t.asDiagonal()).squaredNorm();
      }
    } else {
      const double nf = static_cast<double>(n - block);
      const Eigen::RowVectorXd mu_p = -Xp.colwise().sum() / nf;  // the other frames' mean
      const Eigen::RowVectorXd mu_t = -Yt.colwise().sum() / nf;  // (all frames sum to 0)
      // Sums of products about the other frames' mean, over the other frames.
      const MatrixXd Gf_pp = Gpp - Xp.transpose() * Xp - nf * mu_p.transpose() * mu_p;
      const MatrixXd Gf_pt = Gpt - Xp.transpose() * Yt - nf * mu_p.transpose() * mu_t;
      const Eigen::SelfAdjointEigenSolver<MatrixXd> es(Gf_pp);
      const VectorXd evf = es.eigenvalues().cwiseMax(0.0);
      const MatrixXd VtGf = es.eigenvectors().transpose() * Gf_pt;
      MatrixXd Xc = Xp;
      Xc.rowwise() -= mu_p;
      const MatrixXd XV = Xc * es.eigenvectors();
      MatrixXd truth = Yt;
      truth.rowwise() -= mu_t;
      for (int a = 0; a < kRidgeAlphas; ++a) {
        const VectorXd shrink = (evf.array() + lambda_of(a)).inverse();
        const MatrixXd fit = XV * (shrink.asDiagonal() * VtGf);
        err[a] += ((fit - truth) * inv_scale_t.asDiagonal()).squaredNorm();
      }
    }
  }
  // The largest penalty whose error is within kRidgeTie of the smallest: a
  // choice between two penalties whose errors differ by rounding only would
  // be made by the rounding, and builds that round differently (native and
  // wasm) would fill differently. Within 0.1 % the stronger penalty is the
  // safer fill anyway.
  constexpr double kRidgeTie = 1e-3;
  double least = std::numeric_limits<double>::infinity();
  for (int a = 0; a < kRidgeAlphas; ++a)
    if (std::isfinite(err[a])) least = std::min(least, err[a]);
  int best = kRidgeAlphas - 1;
  if (std::isfinite(least))
    for (int a = kRidgeAlphas - 1; a >= 0; --a)
      if (std::isfinite(err[a]) && err[a] <= least * (1 + kRidgeTie)) {
        best = a;
        break;
      }
  const VectorXd shrink = (ev.array() + lambda_of(best)).inverse();
  const MatrixXd beta = V * (shrink.asDiagonal() * VtG);
  for (Index i = 0; i < np; ++i) B.row(pred[i]) = beta.row(i);
  return B;
}

// Runs one reconstruction and writes the missing samples of the target
// markers in job.frames. Returns "" on success or the reason it could not.
std::string run_job(Trial& t, const Prepared& p, const Job& job, const FillOptions& opt,
                    int* pcs_used, GramCache* cache, bool ridge = false) {
  heartbeat();
  const int cm = static_cast<int>(job.columns.size());
  const Index d = 3 * cm;
  const Index n = static_cast<Index>(job.train.size());
  char buf[200];
  const int others = cm - static_cast<int>(std::count(job.target.begin(), job.target.end(), 1));
  if (others < kMinOtherMarkers)
    return "fewer than 3 other markers are measured throughout the gap";
  // Fewer complete frames than coordinates is fine: the covariance then has
  // rank n - 1 and the kept PCs lie inside it (zero eigenvalues add nothing
  // to the singular-value share). Below kMinTrainingFrames there is too little
  // motion to learn a coordination from.
  if (n < kMinTrainingFrames) {
    std::snprintf(buf, sizeof buf,
                  "only %lld complete frames to learn from (the PCA needs at least %d frames in "
                  "which all %lld of its markers are measured)",
                  static_cast<long long>(n), kMinTrainingFrames, static_cast<long long>(d / 3));
    return buf;
  }
  const double* xyz = t.xyz.data();
  // Per-frame centre: the markers with no gap anywhere (the paper's rule); when
  // there are none, the job's own non-target markers, which are measured in
  // every frame the job uses (Gapless extension).
  auto centres = [&](const std::vector<int>& frames) {
    std::vector<double> c(frames.size() * 3, 0.0);
    for (size_t r = 0; r < frames.size(); ++r) {
      const size_t f = static_cast<size_t>(frames[r]);
      if (!p.complete.empty()) {
        for (int a = 0; a < 3; ++a) c[r * 3 + a] = p.centre[f * 3 + a];
        continue;
      }
      int k = 0;
      for (int j = 0; j < cm; ++j) {
        if (job.target[j]) continue;
        for (int a = 0; a < 3; ++a) c[r * 3 + a] += xyz[(f * p.markers + job.columns[j]) * 3 + a];
        ++k;
      }
      for (int a = 0; a < 3; ++a) c[r * 3 + a] /= k;
    }
    return c;
  };
  // Column c of a posture matrix over `frames`: centred coordinate c.
  // Blocks of kFillRows rows: the block's frames stay in cache while every
  // column is written (column by column over the whole trial, each column
  // re-read the trial from memory: on a 120 000-frame trial that pass was a
  // quarter of auto's time). The values are the same. Rows [first, last)
  // of that matrix into X's first rows; `centre` holds every row's.
  auto fill_rows = [&](MatrixXd& X, const std::vector<int>& frames, const std::vector<double>& centre,
                       size_t first, size_t last) {
    constexpr size_t kFillRows = 256;
    for (size_t r0 = first; r0 < last; r0 += kFillRows) {
      if ((r0 - first) % (64 * kFillRows) == 0) heartbeat();
      const size_t r1 = std::min(last, r0 + kFillRows);
      for (Index c = 0; c < d; ++c) {
        const int m = job.columns[c / 3], a = static_cast<int>(c % 3);
        double* col = X.col(c).data();
        for (size_t r = r0; r < r1; ++r) {
          const size_t f = static_cast<size_t>(frames[r]);
          col[r - first] = xyz[(f * p.markers + m) * 3 + a] - centre[r * 3 + a];
        }
      }
    }
  };
  auto fill_columns = [&](MatrixXd& X, const std::vector<int>& frames,
                          const std::vector<double>& centre) {
    fill_rows(X, frames, centre, 0, frames.size());
  };
  VectorXd mean(d), scale(d);  // scale: weight / population SD (constant -> SD 1)
  // A column whose SD is at rounding level next to the others' (a donor
  // coordinate that is constant in a segment frame, up to rounding) is
  // constant: dividing by its SD would blow rounding up to the data's scale,
  // and builds that round differently would fill differently.
  auto set_scale = [&](const VectorXd& sd) {
    const double floor = sd.maxCoeff() * kConstantSd;
    for (Index c = 0; c < d; ++c)
      scale[c] = job.weight[c / 3] / (sd[c] > floor && sd[c] > 0 ? sd[c] : 1.0);
  };
  MatrixXd cov;
  GramCache::Moments mo;
  if (cache && cache->moments(job.columns, &mo)) {
    // Shared per-pattern sums: the same covariance without a pass over frames.
    mean = mo.mean;
    VectorXd sd(d);
    for (Index c = 0; c < d; ++c)
      sd[c] = std::sqrt(std::max(0.0, mo.gram(c, c)) / static_cast<double>(n));
    set_scale(sd);
    cov = scale.asDiagonal() * mo.gram * scale.asDiagonal();
  } else {
    // The training rows, centred and scaled, slice by slice (same_math.h):
    // on a 120 000-frame trial the whole matrix was 170 MB per PCA, which
    // kept two of local's segment PCAs from running side by side.
    const std::vector<double> centre = centres(job.train);
    MatrixXd X;
    if (static_cast<size_t>(n) * d * sizeof(double) <= kWholeMatrixBytes) {
      X.resize(n, d);
      fill_columns(X, job.train, centre);
    }
    const RowsFn rows = [&](MatrixXd& Z, Index first, Index count) {
      if (X.size() > 0)
        Z.topRows(count) = X.middleRows(first, count);
      else
        fill_rows(Z, job.train, centre, static_cast<size_t>(first),
                  static_cast<size_t>(first + count));
    };
    VectorXd sd;
    streamed_moments(n, d, rows, &mean, &sd);
    set_scale(sd);
    streamed_gram(n, d, rows, mean, scale, &cov);
  }
  std::vector<Index> target_cols;
  for (int c = 0; c < cm; ++c)
    if (job.target[c])
      for (int a = 0; a < 3; ++a) target_cols.push_back(3 * c + a);
  const Index g = static_cast<Index>(target_cols.size());
  MatrixXd B;  // d x g: maps a zeroed, normalised posture to the targets
  if (ridge) {
    // Blocked cross-validation: kRidgeFolds blocks of training frames, each
    // as long as the longest run of frames to reconstruct (at most a fold's
    // share), spread evenly over the training frames.
    const Index folds = kRidgeFolds;
    const Index block = std::max<Index>(1, std::min<Index>(longest_run(job.frames), n / folds));
    std::vector<int> block_frames;
    for (Index k = 0; k < folds; ++k) {
      const Index first = k * (n - block) / (folds - 1);
      for (Index r = 0; r < block; ++r) block_frames.push_back(job.train[first + r]);
    }
    MatrixXd Zb(static_cast<Index>(block_frames.size()), d);
    fill_columns(Zb, block_frames, centres(block_frames));
    Zb.rowwise() -= mean.transpose();
    Zb = Zb * scale.asDiagonal();
    B = ridge_map(cov, n, Zb, block, target_cols, scale);
  } else {
    MatrixXd cov_z = cov;
    for (Index c : target_cols) {
      cov_z.row(c).setZero();
      cov_z.col(c).setZero();
    }
    VectorXd ev_ng, ev_z;
    MatrixXd png, pz;
    sorted_eigen(cov, ev_ng, png);
    sorted_eigen(cov_z, ev_z, pz);

    int k;
    if (job.fixed_pcs > 0) {
      k = std::min<int>(job.fixed_pcs, static_cast<int>(d) - 3);
    } else {
      k = std::max(pcs_for_share(ev_ng, opt.min_cum_sv), pcs_for_share(ev_z, opt.min_cum_sv));
    }
    // Rank-revealing cut: PCs whose eigenvalue is at rounding level (the
    // zeroed columns of cov_z, and with fewer frames than coordinates the null
    // space of both) are arbitrary directions the data never moved along; a
    // reconstruction through them amplifies rounding, so builds that round
    // differently (native and wasm) would disagree by metres. They are never
    // kept.
    const auto numerical_rank = [](const VectorXd& ev) {
      const double tol = std::max(ev(0), 0.0) * kRankTolerance;
      Index r = 0;
      while (r < ev.size() && ev(r) > tol) ++r;
      return static_cast<int>(r);
    };
    const int rank = std::min(numerical_rank(ev_ng), numerical_rank(ev_z));
    k = std::min(k, rank);
    k = std::max(1, std::min<int>(k, static_cast<int>(d)));
    if (pcs_used) *pcs_used = k;
    MatrixXd png_k = png.leftCols(k), pz_k = pz.leftCols(k);
    fix_signs(png_k, pz_k, opt.signs);

    MatrixXd png_t(g, k);  // rows of PC_no-gaps for the reconstructed columns
    for (Index i = 0; i < g; ++i) png_t.row(i) = png_k.row(target_cols[i]);
    if (opt.basis == Basis::Reference) {
      const MatrixXd T = png_k.transpose() * pz_k;
      B = pz_k * (T * png_t.transpose());
    } else {
      B = pz_k * ((pz_k.transpose() * png_k) * png_t.transpose());
    }
  }

  // R = M_zeros * B with M_zeros = (X - mean) * diag(scale), target columns
  // zeroed: fold the scaling into B's rows instead of scaling M.
  for (Index c : target_cols) B.row(c).setZero();
  const MatrixXd Bs = scale.asDiagonal() * B;
  const Eigen::RowVectorXd offset = mean.transpose() * Bs;
  const Index nf = static_cast<Index>(job.frames.size());
  MatrixXd Mz(nf, d);
  const std::vector<double> frame_centre = centres(job.frames);
  fill_columns(Mz, job.frames, frame_centre);
  for (Index c : target_cols) Mz.col(c).setZero();  // may hold NaN (the gap)
  if (!Mz.allFinite()) return "a marker used for the reconstruction is missing in a gap frame";
  const MatrixXd R = (Mz * Bs).rowwise() - offset;
  if (!R.allFinite()) return "the reconstruction is not finite (degenerate data)";

  for (Index r = 0; r < nf; ++r) {
    const int f = job.frames[r];
    for (Index i = 0; i < g; ++i) {
      const Index c = target_cols[i];
      const int m = job.columns[c / 3], a = static_cast<int>(c % 3);
      double& out = t.at(f, m, a);
      if (std::isnan(out) || !p.ok(f, m))
        out = R(r, i) / scale[c] + mean[c] + frame_centre[r * 3 + a];
    }
  }
  return "";
}

// Resolves a neighbour name: exact, or the part after a "Subject:" prefix.
int find_marker(const Trial& t, const std::string& name) {
  for (size_t m = 0; m < t.markers.size(); ++m)
    if (t.markers[m] == name) return static_cast<int>(m);
  for (size_t m = 0; m < t.markers.size(); ++m) {
    const std::string& s = t.markers[m];
    const auto colon = s.rfind(':');
    if (colon != std::string::npos && s.compare(colon + 1, std::string::npos, name) == 0)
      return static_cast<int>(m);
  }
  return -1;
}

void record(FillReport& report, const std::vector<Gap>& gaps, int marker, Method method,
            const std::string& reason) {
  for (const Gap& gap : gaps) {
    if (marker >= 0 && gap.marker != marker) continue;
    GapResult r;
    r.gap = gap;
    r.method = method;
    r.filled = reason.empty();
    r.reason = reason;
    report.gaps.push_back(r);
  }
}

}  // namespace

namespace {

std::vector<int> frames_where(int frames, const std::function<bool(int)>& pred) {
  std::vector<int> out;
  for (int f = 0; f < frames; ++f)
    if (pred(f)) out.push_back(f);
  return out;
}

// The frames of `gaps` of the markers `of` selects, ascending.
// Every caller lists every missing sample of the markers it fills, except
// fill_trained, whose training frames' missing samples are no gaps: they are
// neither reconstructed nor make a donor look gapped.
std::vector<int> gap_frames(const std::vector<Gap>& gaps, const std::function<bool(int)>& of) {
  std::vector<int> out;
  for (const Gap& gap : gaps)
    if (of(gap.marker))
      for (int f = gap.start; f <= gap.end; ++f) out.push_back(f);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The published weighting: w = exp(-d^2 / (2 sigma^2)), sigma in file units.
struct Gauss {
  double sigma;
  // same_exp: the page and the CLI weigh alike (same_math.h).
  double operator()(double dist) const { return same_exp(-dist * dist / (2 * sigma * sigma)); }
};

// pca2013 and R1: all gapped markers at once, their columns zeroed together.
std::string fill_all_at_once(Trial& t, const Prepared& p, const FillOptions& opt,
                             const std::vector<Gap>& gaps, const std::vector<int>& usable,
                             const std::vector<double>& named_weight, const Gauss& gauss,
                             FillReport& report) {
  const Method method = opt.method;
  Job job;
  job.columns = usable;
  std::vector<char> is_gapped(p.markers, 0);
  for (int g : p.gapped) is_gapped[g] = 1;
  for (int m : usable) {
    job.target.push_back(is_gapped[m]);
    if (method == Method::Pca2013) {
      job.weight.push_back(named_weight[m]);
    } else if (is_gapped[m]) {
      job.weight.push_back(opt.gapped_weight);
    } else {
      double dmin = std::numeric_limits<double>::infinity();
      for (size_t gi = 0; gi < p.gapped.size(); ++gi) {
        const double dist = p.dist[gi * p.markers + m];
        if (std::isfinite(dist)) dmin = std::min(dmin, dist);
      }
      job.weight.push_back(std::isfinite(dmin) ? gauss(dmin) : 0.0);
    }
  }
  job.train = frames_where(p.frames, [&](int f) {
    for (int m : usable)
      if (!p.ok(f, m)) return false;
    return true;
  });
  job.frames = gap_frames(gaps, [&](int m) { return is_gapped[m] != 0; });
  if (method == Method::Pca2013) job.fixed_pcs = opt.num_pcs;
  return run_job(t, p, job, opt, &report.pcs_used, nullptr);
}

// R2 for one gapped marker g (index gi among p.gapped): which markers its
// PCA keeps, and the job over those markers.
struct R2Marker {
  const Prepared& p;
  const FillOptions& opt;
  const std::vector<int>& usable;
  const std::vector<char>& is_complete;
  const Gauss& gauss;
  int g;
  const double* dist;  // distance of every marker to g
  double thresh;       // the distal threshold, in file units

  R2Marker(const Prepared& p_, const FillOptions& o, const std::vector<int>& u,
           const std::vector<char>& c, const Gauss& gs, size_t gi)
      : p(p_),
        opt(o),
        usable(u),
        is_complete(c),
        gauss(gs),
        g(p_.gapped[gi]),
        dist(&p_.dist[gi * p_.markers]) {
    double sum = 0;
    int count = 0;
    for (int m : usable)
      if (std::isfinite(dist[m])) sum += (m == g ? 0.0 : dist[m]), ++count;
    thresh = opt.distal_threshold * (count ? sum / count : 0.0);
  }

  // The markers kept to reconstruct g in `gap_frames`. Other gapped markers
  // are dropped (zeroed) when distal or when their gaps overlap these frames
  // (Gløersen & Federolf 2016).
  std::vector<char> keep_set(const std::vector<int>& gap_frames) const {
    auto overlaps = [&](int m) {
      for (int f : gap_frames)
        if (!p.ok(f, m)) return true;
      return false;
    };
    std::vector<char> keep(p.markers, 0);
    std::vector<int> distal;  // non-overlapping but distal gapped markers
    int others = 0;
    for (int m : usable) {
      if (m == g || is_complete[m]) {
        keep[m] = 1;
      } else if (!overlaps(m)) {
        if (std::isfinite(dist[m]) && dist[m] <= thresh)
          keep[m] = 1;
        else if (std::isfinite(dist[m]))
          distal.push_back(m);
      }
      others += keep[m] && m != g;
    }
    // Gapless extension: with fewer than kMinOtherMarkers others left (e.g.
    // no marker is complete), the nearest distal ones are kept, since a PCA
    // of the gapped marker alone would only return its mean.
    std::sort(distal.begin(), distal.end(), [&](int a, int b) { return dist[a] < dist[b]; });
    for (size_t i = 0; others < kMinOtherMarkers && i < distal.size(); ++i, ++others)
      keep[distal[i]] = 1;
    return keep;
  }

  Job make_job(const std::vector<char>& keep, std::vector<int> gap_frames) const {
    Job job;
    for (int m : usable) {
      if (!keep[m]) continue;
      job.columns.push_back(m);
      job.target.push_back(m == g);
      job.weight.push_back(m == g ? opt.gapped_weight : gauss(dist[m]));
    }
    job.train = frames_where(p.frames, [&](int f) {
      for (int m : job.columns)
        if (!p.ok(f, m)) return false;
      return true;
    });
    job.frames = std::move(gap_frames);
    return job;
  }
};

// R2 for one marker: one PCA over all its gaps, or, when that is impossible,
// one per group of gaps that keep the same markers.
void fill_r2_marker(Trial& t, const Prepared& p, const R2Marker& r2, const std::vector<Gap>& gaps,
                    GramCache* cache, FillReport& report, bool ridge) {
  const FillOptions& opt = r2.opt;
  const int g = r2.g;
  std::vector<int> all_frames = gap_frames(gaps, [&](int m) { return m == g; });
  if (all_frames.empty()) return;  // gapped in training frames only (fill_trained)
  const std::string reason = run_job(t, p, r2.make_job(r2.keep_set(all_frames), all_frames), opt,
                                     &report.pcs_used, cache, ridge);
  if (reason.empty()) {
    record(report, gaps, g, opt.method, reason);
    return;
  }
  // Gapless extension: when the marker's gaps together overlap too many
  // others (typical when every marker has scattered gaps), each gap drops
  // only the markers missing during it. Gaps that keep the same markers
  // share one PCA (same columns, same training frames: the same model).
  std::map<std::vector<char>, std::vector<const Gap*>> groups;
  for (const Gap& gap : gaps) {
    if (gap.marker != g) continue;
    std::vector<int> frames;
    for (int f = gap.start; f <= gap.end; ++f) frames.push_back(f);
    groups[r2.keep_set(frames)].push_back(&gap);
  }
  int filled = 0, total = 0;
  for (const auto& [keep, members] : groups) {
    std::vector<int> frames;
    for (const Gap* gap : members)
      for (int f = gap->start; f <= gap->end; ++f) frames.push_back(f);
    const std::string why =
        run_job(t, p, r2.make_job(keep, std::move(frames)), opt, &report.pcs_used, cache, ridge);
    for (const Gap* gap : members) record(report, {*gap}, -1, opt.method, why);
    filled += why.empty() ? static_cast<int>(members.size()) : 0;
    total += static_cast<int>(members.size());
  }
  if (filled > 0)
    report.warnings.push_back(t.markers[g] + ": one PCA over all its gaps was impossible (" +
                              reason + "); " + std::to_string(filled) + " of " +
                              std::to_string(total) + " gaps were filled gap by gap");
}

}  // namespace

Result<int> pca_fill(Trial& t, const FillOptions& opt, const std::vector<Gap>& gaps,
                     FillReport& report, const ProgressFn& progress, int only_marker,
                     Solver solver) {
  std::vector<double> named_weight(t.num_markers(), 1.0);
  if (opt.method == Method::Pca2013) {
    for (const auto* list : {&opt.second, &opt.near}) {
      for (const std::string& name : *list) {
        const int m = find_marker(t, name);
        if (m < 0) return make_error("unknown neighbour marker '" + name + "'");
        named_weight[m] = list == &opt.near ? opt.near_weight : opt.second_weight;
      }
    }
  }
  if (only_marker >= 0 && (opt.method != Method::Pca || opt.strategy != Strategy::R2))
    return make_error("filling a single marker is only supported for pca R2");
  if (solver == Solver::Ridge && (opt.method != Method::Pca || opt.strategy != Strategy::R2))
    return make_error("the ridge solver is only supported for pca R2 (as local runs it)");
  same_eigen_blocking();
  Prepared p = prepare(t, report, only_marker);
  const Method method = opt.method;
  for (const Gap& gap : gaps)
    if (p.never[gap.marker] && (only_marker < 0 || gap.marker == only_marker))
      record(report, {gap}, -1, method, "marker never measured in this trial");
  if (p.gapped.empty()) return 0;

  const double mm = mm_per_unit(t.units);
  const Gauss gauss{opt.sigma_mm / (mm > 0 ? mm : 1.0)};
  std::vector<int> usable;  // every marker measured somewhere
  for (int m = 0; m < p.markers; ++m)
    if (!p.never[m]) usable.push_back(m);

  if (method == Method::Pca2013 || opt.strategy == Strategy::R1) {
    const std::string reason =
        fill_all_at_once(t, p, opt, gaps, usable, named_weight, gauss, report);
    for (int g : p.gapped) record(report, gaps, g, method, reason);
    if (progress) progress(1, 1, "all gapped markers");
    return 0;
  }

  // R2: one gapped marker at a time. With global centring every job sees the
  // same centred coordinates, so their per-pattern sums can be shared.
  std::unique_ptr<GramCache> cache;
  if (!p.complete.empty() && (only_marker < 0 ? p.gapped.size() > 1 : false))
    cache = std::make_unique<GramCache>(t.xyz, p.centre, p.present, p.frames, p.markers,
                                        kGramCacheBytes);
  std::vector<char> is_complete(p.markers, 0);
  for (int m : p.complete) is_complete[m] = 1;
  int done = 0;
  for (size_t gi = 0; gi < p.gapped.size(); ++gi) {
    const int g = p.gapped[gi];
    if (only_marker >= 0 && g != only_marker) continue;
    fill_r2_marker(t, p, R2Marker(p, opt, usable, is_complete, gauss, gi), gaps, cache.get(),
                   report, solver == Solver::Ridge);
    if (progress) progress(++done, static_cast<int>(p.gapped.size()), t.markers[g]);
  }
  return 0;
}

}  // namespace gapless
