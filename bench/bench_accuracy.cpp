// Accuracy benchmark on the real recordings of the data dir:
//  1. Federolf (2013) Tables 1-4 protocol on the balance trial: 8 markers
//     deleted after 430 / 2150 / 3870 frames, every method.
//  2. Figures 4, 6 and 7 of the paper on the balance trial, as SVG.
//  3. Real gap patterns (trials with gaps) imposed on gap-free trials and
//     short crops of them, and the paper's protocol on the gap-free trials
//     other than the balance trial (see the comment of section 3
//     for the environment variables that run a subset).
//  4. Training on other trials: halves of three trials train each other
//     (GAPLESS_BENCH_ONLY=4 runs it alone).
//  5. Short crops of the gap-free trials, one marker missing for most of
//     each (GAPLESS_BENCH_ONLY=5 runs it alone).
//  6. Faults that leave a marker where it cannot be on its segment (stuck
//     back elsewhere, a ghost, a frozen value) around a gap
//     (GAPLESS_BENCH_ONLY=6 runs it alone).
//  7. The gap-free trials at lower sample rates (GAPLESS_BENCH_ONLY=7).
// Prints markdown to stdout, writes SVGs into argv[1] (default docs/figures).
// Every method runs with its default options: nothing is tuned to the data.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../tests/cpp/paper_tables.h"
#include "gapless/evaluate.h"
#include "gapless/io.h"
#include "svg_plot.h"

using namespace gapless;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kBalance = "federolf2013/OneLegBalancing_18seconds_noGaps.trc";

std::string data_dir() {
  const char* env = std::getenv("GAPLESS_DATA");
  return env && *env ? env : GAPLESS_DEFAULT_DATA;
}

Result<Trial> load(const std::string& rel) {
  std::ifstream in(data_dir() + "/" + rel, std::ios::binary);
  if (!in) return make_error("cannot open " + data_dir() + "/" + rel);
  std::ostringstream ss;
  ss << in.rdbuf();
  return read_trial(ss.str());
}

// Runs fn(0..n-1) on all cores; results go into slots indexed by i, so the
// output does not depend on scheduling.
void parallel_for(int n, const std::function<void(int)>& fn) {
  const int threads = std::max(1, std::min<int>(n, std::thread::hardware_concurrency()));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&]() {
      for (int i; (i = next++) < n;) fn(i);
    });
  for (std::thread& t : pool) t.join();
}

int marker_index(const Trial& t, const std::string& name) {
  for (size_t m = 0; m < t.markers.size(); ++m)
    if (t.markers[m] == name) return static_cast<int>(m);
  return -1;
}

// The method alone, as the papers run it: no self-validation (auto always
// validates).
// GAPLESS_BENCH_SOLVER=pca|ridge: local's solver (FillOptions::solver) for
// every run, to compare them; unset, the default.
FillOptions options_for(Method method, Strategy strategy = Strategy::R2) {
  FillOptions o;
  o.method = method;
  o.validate = false;
  o.strategy = strategy;
  if (const char* solver = std::getenv("GAPLESS_BENCH_SOLVER")) {
    if (std::string(solver) == "ridge") o.solver = Solver::Ridge;
    if (std::string(solver) == "pca") o.solver = Solver::Pca;
  }
  return o;
}

// pca2013 with the neighbour lists of Tables 1-4 for `marker`.
FillOptions pca2013_for(const std::string& marker) {
  FillOptions o = options_for(Method::Pca2013);
  for (const paper::TableRow& row : paper::tables_3_and_4())
    if (row.marker == marker) o.near = row.near, o.second = row.second;
  return o;
}

// Euclidean error (mm) of every removed sample, NaN where the method left it
// unfilled. `removed` lists (frame, marker) pairs in a fixed order.
struct Removed {
  std::vector<std::pair<int, int>> samples;
  std::vector<int> gap_length;  // per sample: length of the imposed gap holding it
  std::vector<int> gap;         // per sample: index into `gaps` (section 3 only)
  std::vector<Gap> gaps;        // the imposed gaps (section 3 only)
};

std::vector<double> errors_after_fill(const Trial& truth, const Trial& gapped,
                                      const Removed& removed, const FillOptions& options,
                                      FillReport* report = nullptr) {
  Trial work = gapped;
  Result<FillReport> r = fill(work, options);
  std::vector<double> err(removed.samples.size(), kNaN);
  if (!r) {
    std::fprintf(stderr, "fill failed (%s): %s\n", method_name(options.method), r.error().c_str());
    return err;
  }
  if (report) *report = std::move(*r);
  const double mm = mm_per_unit(truth.units);
  for (size_t i = 0; i < removed.samples.size(); ++i) {
    const auto [f, m] = removed.samples[i];
    if (work.missing(f, m)) continue;
    double e2 = 0;
    for (int a = 0; a < 3; ++a) e2 += std::pow(work.at(f, m, a) - truth.at(f, m, a), 2);
    err[i] = std::sqrt(e2) * mm;
  }
  return err;
}

// Removes `marker` in frames [start, start + length) of a copy of `truth`.
Trial punch(const Trial& truth, int marker, int start, int length, Removed* removed) {
  Trial g = truth;
  for (int f = start; f < start + length; ++f) {
    for (int a = 0; a < 3; ++a) g.at(f, marker, a) = kNaN;
    removed->samples.push_back({f, marker});
    removed->gap_length.push_back(length);
  }
  return g;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : kNaN;
}

std::string fmt(double v, const char* spec = "%.2f") {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

// ---------------------------------------------------------------- section 1

struct MethodRow {
  std::string name;
  FillOptions options;
  bool per_marker_neighbours = false;  // pca2013: the tables' neighbour lists
};

std::vector<MethodRow> paper_methods() {
  return {{"linear", options_for(Method::Linear)},
          {"spline", options_for(Method::Spline)},
          {"pca2013 (tables' neighbours, 40 PCs)", options_for(Method::Pca2013), true},
          {"pca (R2)", options_for(Method::Pca)},
          {"local", options_for(Method::Local)},
          {"blend", options_for(Method::Blend)},
          {"auto", options_for(Method::Auto)}};
}

void paper_protocol(const Trial& t) {
  const std::vector<MethodRow> methods = paper_methods();
  const auto& rows = paper::tables_3_and_4();
  const int nk = static_cast<int>(paper::kKeepFrames.size());
  const int n = static_cast<int>(methods.size() * nk * rows.size());
  std::vector<Evaluation> ev(n);
  parallel_for(n, [&](int i) {
    const int r = i % rows.size(), k = (i / rows.size()) % nk, m = i / (rows.size() * nk);
    const FillOptions o =
        methods[m].per_marker_neighbours ? pca2013_for(rows[r].marker) : methods[m].options;
    Result<Evaluation> e = evaluate_deletion(t, rows[r].marker, paper::kKeepFrames[k], o);
    if (e) ev[i] = std::move(*e);
  });
  auto at = [&](int m, int k, int r) -> const Evaluation& {
    return ev[(m * nk + k) * rows.size() + r];
  };

  std::printf("## 1. Paper protocol: balance trial, one marker deleted after N frames\n\n");
  std::printf(
      "Mean and max Euclidean error (mm) over the deleted frames, each averaged over "
      "the 8 markers of Tables 1–4 (LHEE LANK LKNE LASIS LSHO LELB LWRA LFHD); "
      "\"worst\" is the largest max of the 8.\n\n");
  std::printf("| method |");
  for (int keep : paper::kKeepFrames)
    std::printf(" %d: mean | %d: max | %d: worst |", keep, keep, keep);
  std::printf("\n|---|");
  for (int k = 0; k < nk; ++k) std::printf("---|---|---|");
  std::printf("\n");
  for (size_t m = 0; m < methods.size(); ++m) {
    std::printf("| %s |", methods[m].name.c_str());
    for (int k = 0; k < nk; ++k) {
      double sm = 0, sx = 0, worst = 0;
      int unfilled = 0;
      for (size_t r = 0; r < rows.size(); ++r) {
        const Evaluation& e = at(m, k, r);
        if (e.compared == 0 || e.unfilled > 0) ++unfilled;
        sm += e.mean_euclid, sx += e.max_euclid, worst = std::max(worst, e.max_euclid);
      }
      if (unfilled == static_cast<int>(rows.size()))
        std::printf(" n/a (end gap) | n/a (end gap) | n/a (end gap) |");
      else if (unfilled > 0)
        std::printf(" %d of 8 unfilled | | |", unfilled);
      else
        std::printf(" %.2f | %.2f | %.2f |", sm / rows.size(), sx / rows.size(), worst);
    }
    std::printf("\n");
  }

  std::printf("\nPer marker, mean / max Euclidean error (mm):\n\n| marker |");
  const int shown[] = {2, 3, 4, 6};  // pca2013, pca, local, auto
  const char* short_name[] = {"", "", "pca2013", "pca", "local", "blend", "auto"};
  for (int keep : paper::kKeepFrames)
    for (int m : shown) std::printf(" %d: %s |", keep, short_name[m]);
  std::printf("\n|---|");
  for (int k = 0; k < nk * 4; ++k) std::printf("---|");
  std::printf("\n");
  for (size_t r = 0; r < rows.size(); ++r) {
    std::printf("| %s |", rows[r].marker.c_str());
    for (int k = 0; k < nk; ++k)
      for (int m : shown) {
        const Evaluation& e = at(m, k, r);
        std::printf(" %.2f / %.1f |", e.mean_euclid, e.max_euclid);
      }
    std::printf("\n");
  }
  // Which candidate auto chose for the deleted stretch.
  std::map<std::string, int> chosen;
  for (int k = 0; k < nk; ++k)
    for (size_t r = 0; r < rows.size(); ++r)
      for (const GapResult& g : at(6, k, r).report.gaps) ++chosen[method_name(g.method)];
  std::string line;
  for (const auto& [name, count] : chosen)
    line += (line.empty() ? "" : ", ") + name + " " + std::to_string(count);
  std::printf(
      "\nauto chose, over the 24 deletions: %s (linear and spline cannot fill an end "
      "gap).\n\n",
      line.c_str());
}

// ---------------------------------------------------------------- section 2

const char* const kFigMarkers[] = {"LKNE", "LSHO", "LWRA"};
const char* const kMarkerColor[] = {"#1f77b4", "#d62728", "#2ca02c"};

void figure4(const Trial& t, const std::string& out_dir) {
  std::vector<double> seconds;
  for (double s = 1.0; s <= 17.0 + 1e-9; s += 0.5) seconds.push_back(s);
  const int ns = static_cast<int>(seconds.size());
  // [method (pca2013, pca)][marker][step]
  std::vector<double> err(2 * 3 * ns, kNaN);
  parallel_for(2 * 3 * ns, [&](int i) {
    const int s = i % ns, mk = (i / ns) % 3, me = i / (3 * ns);
    const FillOptions o = me == 0 ? pca2013_for(kFigMarkers[mk]) : options_for(Method::Pca);
    const int keep = static_cast<int>(std::lround(seconds[s] * t.rate));
    Result<Evaluation> e = evaluate_deletion(t, kFigMarkers[mk], keep, o);
    if (e && e->unfilled == 0) err[i] = e->mean_euclid;
  });
  svg::Plot p;
  p.title = "Fig. 4 (balance): error vs input length";
  p.x_label = "input (measured) length of the marker, s (rest of the 17.9 s deleted)";
  p.y_label = "mean Euclidean error, mm";
  p.note = "steps of 0.5 s; broken lines: 430 / 2150 / 3870 frames (Tables 1-4)";
  p.x_marks = {430 / t.rate, 2150 / t.rate, 3870 / t.rate};
  for (int me = 0; me < 2; ++me)
    for (int mk = 0; mk < 3; ++mk) {
      svg::Series s;
      s.name = std::string(kFigMarkers[mk]) + (me == 0 ? " pca2013" : " pca");
      s.color = kMarkerColor[mk];
      s.dashed = me == 1;
      s.x = seconds;
      s.y.assign(err.begin() + (me * 3 + mk) * ns, err.begin() + (me * 3 + mk + 1) * ns);
      p.series.push_back(s);
    }
  svg::write(p, out_dir + "/fig4.svg");
  std::printf(
      "### Figure 4: mean Euclidean error (mm) vs input length (balance trial)\n\n"
      "![Figure 4](figures/fig4.svg)\n\n| input s |");
  for (int me = 0; me < 2; ++me)
    for (const char* m : kFigMarkers) std::printf(" %s %s |", m, me == 0 ? "pca2013" : "pca");
  std::printf("\n|---|---|---|---|---|---|---|\n");
  for (int s = 0; s < ns; ++s) {
    if (std::fmod(seconds[s], 2.0) != 1.0 && s != ns - 1) continue;  // table: every 2 s
    std::printf("| %.1f |", seconds[s]);
    for (int c = 0; c < 6; ++c) std::printf(" %s |", fmt(err[c * ns + s]).c_str());
    std::printf("\n");
  }
  std::printf("\n");
}

void figure6(const Trial& t, const std::string& out_dir) {
  std::vector<int> pcs;
  for (int k = 5; k <= 111; ++k) pcs.push_back(k);
  const int np = static_cast<int>(pcs.size());
  std::vector<double> err(3 * np, kNaN);
  const int keep = static_cast<int>(t.num_frames()) / 2;
  parallel_for(3 * np, [&](int i) {
    const int k = i % np, mk = i / np;
    FillOptions o = pca2013_for(kFigMarkers[mk]);
    o.num_pcs = pcs[k];
    Result<Evaluation> e = evaluate_deletion(t, kFigMarkers[mk], keep, o);
    if (e && e->unfilled == 0) err[i] = e->mean_euclid;
  });
  svg::Plot p;
  p.title = "Fig. 6 (balance): pca2013 error vs number of PCs, 50% deleted";
  p.x_label = "number of PC vectors";
  p.y_label = "mean Euclidean error, mm";
  p.note = "pca2013 keeps at most 3m-3 = 108 PCs, so 108-111 coincide; broken line: 40 (default)";
  p.x_marks = {40};
  std::printf(
      "### Figure 6: pca2013 mean Euclidean error (mm) vs number of PCs, %d of %zu "
      "frames kept\n\n![Figure 6](figures/fig6.svg)\n\n"
      "| marker | at 5 | at 20 | at 40 (default) | at 60 | at 111 | best (PCs) |\n"
      "|---|---|---|---|---|---|---|\n",
      keep, t.num_frames());
  for (int mk = 0; mk < 3; ++mk) {
    svg::Series s;
    s.name = kFigMarkers[mk];
    s.color = kMarkerColor[mk];
    s.markers = false;
    for (int k = 0; k < np; ++k) s.x.push_back(pcs[k]), s.y.push_back(err[mk * np + k]);
    p.series.push_back(s);
    const auto best = std::min_element(s.y.begin(), s.y.end());
    auto e_at = [&](int k) { return fmt(err[mk * np + (k - 5)]); };
    std::printf("| %s | %s | %s | %s | %s | %s | %.2f (%d) |\n", kFigMarkers[mk], e_at(5).c_str(),
                e_at(20).c_str(), e_at(40).c_str(), e_at(60).c_str(), e_at(111).c_str(), *best,
                pcs[best - s.y.begin()]);
  }
  std::printf("\n");
  svg::write(p, out_dir + "/fig6.svg");
}

void figure7(const Trial& t, const std::string& out_dir) {
  const int marker = marker_index(t, "LKNE");
  const int start = static_cast<int>(t.num_frames()) / 2;
  std::vector<int> lengths;
  for (int L = 2; L <= 98; L += 4) lengths.push_back(L);
  struct M {
    const char* name;
    FillOptions o;
  };
  const std::vector<M> methods = {{"spline", options_for(Method::Spline)},
                                  {"linear", options_for(Method::Linear)},
                                  {"pca (R2)", options_for(Method::Pca)},
                                  {"pca2013", pca2013_for("LKNE")},
                                  {"auto", options_for(Method::Auto)}};
  const int nl = static_cast<int>(lengths.size()), nm = static_cast<int>(methods.size());
  std::vector<double> err(nl * nm, kNaN);
  parallel_for(nl * nm, [&](int i) {
    const int l = i % nl, m = i / nl;
    Removed removed;
    const Trial g = punch(t, marker, start, lengths[l], &removed);
    err[i] = mean_of(errors_after_fill(t, g, removed, methods[m].o));
  });
  svg::Plot p;
  p.title = "Fig. 7 (balance): interior gap of LKNE from frame " + std::to_string(start);
  p.x_label = "gap length, frames (240 Hz)";
  p.y_label = "mean Euclidean error, mm";
  p.log_y = true;
  std::printf(
      "### Figure 7: mean Euclidean error (mm) vs gap length, LKNE gap from frame %d\n\n"
      "![Figure 7](figures/fig7.svg)\n\n| gap frames |",
      start);
  for (const M& m : methods) std::printf(" %s |", m.name);
  std::printf("\n|---|");
  for (int m = 0; m < nm; ++m) std::printf("---|");
  std::printf("\n");
  for (int m = 0; m < nm; ++m) {
    svg::Series s;
    s.name = methods[m].name;
    for (int l = 0; l < nl; ++l) s.x.push_back(lengths[l]), s.y.push_back(err[m * nl + l]);
    p.series.push_back(s);
  }
  for (int l = 0; l < nl; ++l) {
    std::printf("| %d |", lengths[l]);
    for (int m = 0; m < nm; ++m) std::printf(" %s |", fmt(err[m * nl + l]).c_str());
    std::printf("\n");
  }
  std::printf("\n");
  svg::write(p, out_dir + "/fig7.svg");
}

// ---------------------------------------------------------------- section 3
//
// Trust in auto: the real occlusion patterns of the data dir
// imposed on its gap-free trials and on short crops of them; auto against
// every single method on the samples both fill, coverage, the calibration
// of auto's expected error, gaps filled more than 50 mm off, where auto's
// choice goes wrong, its stability over seeds; and the paper's protocol (one
// marker deleted from N % of the trial on) on the gap-free trials other than
// the balance trial. Section 3's markdown is collected and printed after a
// "targets vs today" summary computed from it.
//
// Environment (all optional; for quick subsets while iterating):
//   GAPLESS_BENCH_ONLY=3             section 3 only (skips sections 1-2)
//   GAPLESS_BENCH_TARGETS=Dance,...  targets whose name contains one of these
//   GAPLESS_BENCH_PATTERNS=walking2  pattern sources likewise
//   GAPLESS_BENCH_SEEDS=2            imposition seeds 1..N (default 5)
//   GAPLESS_BENCH_STABILITY=0        skip auto with validation seeds 2-5
//   GAPLESS_BENCH_THREADS=1          worker threads (default: all cores)

std::string g_out;  // section 3's markdown, printed after its summary

void say(const char* format, ...) __attribute__((format(printf, 1, 2)));
void say(const char* format, ...) {
  va_list ap, copy;
  va_start(ap, format);
  va_copy(copy, ap);
  char buf[2048];
  const int n = std::vsnprintf(buf, sizeof buf, format, ap);
  if (n >= static_cast<int>(sizeof buf)) {
    std::string s(static_cast<size_t>(n) + 1, '\0');
    std::vsnprintf(&s[0], s.size(), format, copy);
    s.resize(n);
    g_out += s;
  } else if (n > 0) {
    g_out.append(buf, n);
  }
  va_end(copy);
  va_end(ap);
}

std::vector<std::string> env_list(const char* name) {
  std::vector<std::string> out;
  const char* v = std::getenv(name);
  if (!v) return out;
  std::stringstream ss(v);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

bool selected(const std::vector<std::string>& filter, const std::string& name) {
  if (filter.empty()) return true;
  for (const std::string& f : filter)
    if (name.find(f) != std::string::npos) return true;
  return false;
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// Gap pattern of a real trial: per marker with gaps, its gaps. Frames where
// no marker at all is measured at the trial's start or end are cropped first
// (btk/Gait.trc's first ~2 s, walking2.c3d's first 206 frames): they are a
// trimming artefact, not occlusions.
struct Pattern {
  std::string name;
  int source_frames = 0;                  // frames of the file
  int frames = 0;                         // after the crop
  int never = 0;                          // labels never measured: no occlusion pattern, left out
  std::vector<std::vector<Gap>> markers;  // Gap::marker unused
};

// Columns the TRC reader names "Unnamed_N" (btk/Gait.trc's ragged extra
// columns) are unlabelled trajectories, not markers of the set: left out.
bool unlabelled(const std::string& name) { return name.rfind("Unnamed_", 0) == 0; }

Pattern pattern_of(const std::string& name, const Trial& t) {
  Pattern p;
  p.name = name;
  const int frames = static_cast<int>(t.num_frames()), nm = static_cast<int>(t.num_markers());
  p.source_frames = frames;
  auto any = [&](int f) {
    for (int m = 0; m < nm; ++m)
      if (!t.missing(f, m) && !unlabelled(t.markers[m])) return true;
    return false;
  };
  int first = 0, last = frames - 1;
  while (first < frames && !any(first)) ++first;
  while (last > first && !any(last)) --last;
  p.frames = last - first + 1;
  std::vector<std::vector<Gap>> per(nm);
  for (const Gap& g : find_gaps(t)) per[g.marker].push_back(g);
  for (int m = 0; m < nm; ++m) {
    if (unlabelled(t.markers[m])) continue;
    std::vector<Gap> gaps;
    int missing = 0;
    for (Gap g : per[m]) {
      g.start = std::max(g.start, first) - first;
      g.end = std::min(g.end, last) - first;
      if (g.end < g.start) continue;
      missing += g.length();
      gaps.push_back(g);
    }
    // A label never measured is not an occlusion pattern.
    if (!gaps.empty() && missing >= p.frames) ++p.never;
    if (!gaps.empty() && missing < p.frames) p.markers.push_back(gaps);
  }
  return p;
}

// The targets: gap-free trials, whole or as short crops (0-based frames
// [from, from + frames)). Short trials are hard for auto.
struct TargetSpec {
  const char* file;
  int from = 0, frames = 0;  // frames 0: the whole trial
};
const TargetSpec kTargets[] = {{kBalance},
                               {"opensim-core/constraintTest.trc"},
                               {"btk/SprintMotion.trc"},
                               {"btk/Dance.c3d"},
                               {"btk/SprintMotion.trc", 338, 450},
                               {"opensim-core/constraintTest.trc", 800, 500}};

// Pattern sources: the earlier five, and the heaviest real occlusion of the
// data dir. btk/FunctionalWalk.c3d's 42 measured markers are
// complete and its 32 other labels never measured: it yields no pattern.
const char* const kPatternFiles[] = {"pyomeca/markers.csv",
                                     "opensim-core/std_walking2_markers.trc",
                                     "btk/Gait.trc",
                                     "kineticstoolkit/sprintbasket.c3d",
                                     "kineticstoolkit/walkingOptiTrack.c3d",
                                     "kineticstoolkit/racing_full.c3d",
                                     "opensim-core/walking2.c3d",
                                     "opensim-core/dataWithBlanksForMissingMarkers.trc",
                                     "btk/FunctionalWalk.c3d"};

// The paper's protocol markers (Federolf 2013: LKNE, LSHO, LWRA), by name.
const char* const kJoints[] = {"knee", "shoulder", "wrist"};
const std::vector<std::string> kJointNames[] = {{"LKNE", "L.Knee.Lat", "L.Knee", "LKnee"},
                                                {"LSHO", "L.AC", "L.Shoulder", "LShoulder"},
                                                {"LWRA", "L.Wrist.Rad", "L.Wrist", "LWrist"}};
// btk/Dance.c3d has generic labels (Channel101...). Its markers sit in rigid
// clusters (distance SD <= 10 mm): the marker of one side's thigh triad
// farthest from the pelvis cluster and nearest the foot cluster (Channel122),
// of the upper-arm triad nearest the trunk and head (Channel117), and of that
// side's hand cluster nearest the upper arm (Channel125).
const std::map<std::string, std::vector<std::string>> kJointsByPosition = {
    {"btk/Dance.c3d", {"Channel122", "Channel117", "Channel125"}}};

struct Target {
  std::string file, name;
  Trial trial;                     // coordinates only
  long own_missing = 0;            // missing samples of the target itself (never scored)
  std::vector<std::string> joint;  // per kJoints: marker used ("" when none)
  bool joints_by_position = false;
};

Trial coordinates(const Trial& t, int from, int frames) {
  Trial c;
  c.markers = t.markers;
  c.units = t.units;
  c.rate = t.rate;
  const size_t w = t.num_markers() * 3;
  c.xyz.assign(t.xyz.begin() + from * w, t.xyz.begin() + (from + frames) * w);
  return c;
}

struct Scenario {
  int target = 0, pattern = 0;
  unsigned seed = 0;
};

// Imposes `p` on a copy of `truth`: the pattern's gapped markers go to
// distinct random target markers (a random subset of them when the pattern
// has more); a pattern longer than the target contributes a random window of
// the target's length, a shorter one has its gap starts scaled by
// target/pattern length (lengths kept, edge gaps stay at the edges). Only
// samples the target measured are removed and scored.
Trial impose(const Trial& truth, const Pattern& p, unsigned seed, Removed* removed) {
  std::mt19937 rng(seed);
  const int T = static_cast<int>(truth.num_frames()), M = static_cast<int>(truth.num_markers());
  std::vector<int> src(p.markers.size()), dst(M);
  for (size_t i = 0; i < src.size(); ++i) src[i] = static_cast<int>(i);
  for (int i = 0; i < M; ++i) dst[i] = i;
  std::shuffle(src.begin(), src.end(), rng);
  std::shuffle(dst.begin(), dst.end(), rng);
  const int offset = p.frames > T ? std::uniform_int_distribution<int>(0, p.frames - T)(rng) : 0;
  const double scale = p.frames > T ? 1.0 : static_cast<double>(T) / p.frames;
  std::vector<char> mask(static_cast<size_t>(T) * M, 0);
  for (size_t i = 0; i < src.size() && static_cast<int>(i) < M; ++i) {
    const int m = dst[i];
    for (const Gap& g : p.markers[src[i]]) {
      int a, b;  // inclusive target frames
      if (p.frames > T) {
        a = std::max(g.start - offset, 0), b = std::min(g.end - offset, T - 1);
      } else if (g.start == 0) {
        a = 0, b = g.length() - 1;
      } else if (g.end == p.frames - 1) {
        a = T - g.length(), b = T - 1;
      } else {
        a = std::max(1, static_cast<int>(std::lround(g.start * scale)));
        b = std::min(a + g.length() - 1, T - 2);
      }
      for (int f = a; f <= b; ++f) mask[static_cast<size_t>(f) * M + m] = 1;
    }
  }
  Trial g;  // coordinates only
  g.markers = truth.markers;
  g.units = truth.units;
  g.rate = truth.rate;
  g.xyz = truth.xyz;
  for (int f = 0; f < T; ++f)
    for (int m = 0; m < M; ++m)
      if (mask[static_cast<size_t>(f) * M + m])
        for (int a = 0; a < 3; ++a) g.at(f, m, a) = kNaN;
  if (!removed) return g;
  // Gaps as imposed (overlapping scaled gaps have merged).
  for (const Gap& gap : find_gaps(g)) {
    bool any = false;
    for (int f = gap.start; f <= gap.end; ++f) {
      if (truth.missing(f, gap.marker)) continue;
      any = true;
      removed->samples.push_back({f, gap.marker});
      removed->gap_length.push_back(gap.length());
      removed->gap.push_back(static_cast<int>(removed->gaps.size()));
    }
    if (any) removed->gaps.push_back(gap);
  }
  return g;
}

const int kBinEdges[] = {10, 50, 200};
const char* const kBinNames[] = {"≤ 10", "11–50", "51–200", "> 200"};
int bin_of(int length) {
  int b = 0;
  while (b < 3 && length > kBinEdges[b]) ++b;
  return b;
}

struct Tally {
  long removed = 0, filled = 0;
  double sum = 0, max = 0;
  std::vector<float> kept;  // for the median (only when asked)
  bool keep = false;
  void add(double e) {
    ++removed;
    if (!std::isfinite(e)) return;
    ++filled, sum += e, max = std::max(max, e);
    if (keep) kept.push_back(static_cast<float>(e));
  }
  std::string median() {
    if (kept.empty()) return "–";
    std::nth_element(kept.begin(), kept.begin() + kept.size() / 2, kept.end());
    return fmt(kept[kept.size() / 2]);
  }
  double mean_value() const { return filled ? sum / filled : kNaN; }
  std::string mean() const { return filled ? fmt(sum / filled) : "–"; }
  std::string share() const { return removed ? fmt(100.0 * filled / removed, "%.1f%%") : "–"; }
};

// Auto's summed error over the summed error of one single method, on the
// samples both filled.
struct Ratio {
  long n = 0;
  double a = 0, s = 0;
  void add(double auto_e, double single_e) {
    if (!std::isfinite(auto_e) || !std::isfinite(single_e)) return;
    ++n, a += auto_e, s += single_e;
  }
  double value() const { return n && s > 0 ? a / s : kNaN; }
  std::string cell() const {
    if (!n) return "–";
    return fmt(value()) + " (" + fmt(a / n, "%.1f") + " / " + fmt(s / n, "%.1f") + ")";
  }
};

// Calibration of auto's expected error: per filled gap, the actual mean
// error against the chosen method's MethodScore (simulated > 0).
constexpr double kBandSlackMm = 0.1;

struct Calibration {
  int gaps = 0, estimated = 0, within = 0, unestimated = 0, under = 0, over = 0;
  // Within the band widened by kBandSlackMm on each side: the gaps whose
  // miss is below any use of the data (an expected 0.02 mm, an actual 0.0001).
  int within_slack = 0;
  long samples = 0, bad_samples = 0, unestimated_samples = 0;
  std::vector<double> ratio;
  void add(double actual, double expected, int n) {  // expected NaN: none
    ++gaps;
    if (!std::isfinite(expected)) {
      ++unestimated, unestimated_samples += n;
      return;
    }
    ++estimated, samples += n;
    within += actual >= 0.5 * expected && actual <= 2 * expected;
    within_slack +=
        actual >= 0.5 * expected - kBandSlackMm && actual <= 2 * expected + kBandSlackMm;
    under += actual > 2 * expected;
    over += actual < 0.5 * expected;
    if (actual > 3 * expected + 2) bad_samples += n;
    if (expected > 0) ratio.push_back(actual / expected);
  }
  double within_share() const { return estimated ? 100.0 * within / estimated : kNaN; }
  double within_slack_share() const {
    return estimated ? 100.0 * within_slack / estimated : kNaN;
  }
  double bad_share() const { return samples ? 100.0 * bad_samples / samples : kNaN; }
  std::string median_ratio() {
    if (ratio.empty()) return "–";
    std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
    return fmt(ratio[ratio.size() / 2]);
  }
};

const MethodScore* chosen_score(const GapResult& g) {
  for (const MethodScore& x : g.expected)
    if (x.method == g.method && x.simulated > 0) return &x;
  return nullptr;
}

struct MultiMethod {
  std::string name;
  FillOptions o;
  bool in_common = true;  // part of the "every method filled it" comparison
};

const char* where_of(const Gap& g) {
  return g.at_start && g.at_end ? "whole trial"
         : g.at_start           ? "start"
         : g.at_end             ? "end"
                                : "interior";
}

// The paper's protocol on the gap-free targets other than the balance trial.
struct PaperRun {
  int target = 0, joint = 0, keep_pct = 0;
  std::vector<Evaluation> ev;  // per paper-protocol method
  std::vector<bool> ok;
};

struct Summary {  // the targets, as measured
  std::vector<std::string> rows;
};

void multigap() {
  const std::vector<std::string> target_filter = env_list("GAPLESS_BENCH_TARGETS");
  const std::vector<std::string> pattern_filter = env_list("GAPLESS_BENCH_PATTERNS");
  const int kSeeds = std::max(1, env_int("GAPLESS_BENCH_SEEDS", 5));
  const bool stability = env_int("GAPLESS_BENCH_STABILITY", 1) != 0;
  constexpr int kValidationSeeds = 5;

  // ------------------------------------------------------------ targets
  std::vector<Target> targets;
  for (const TargetSpec& spec : kTargets) {
    Result<Trial> t = load(spec.file);
    std::string name = spec.file;
    if (spec.frames > 0)
      name += " [" + std::to_string(spec.from) + "–" + std::to_string(spec.from + spec.frames - 1) +
              "]";
    if (!selected(target_filter, name)) continue;
    if (!t) {
      say("(target %s skipped: %s)\n\n", name.c_str(), t.error().c_str());
      continue;
    }
    const int frames = spec.frames > 0 ? std::min<int>(spec.frames, t->num_frames() - spec.from)
                                       : static_cast<int>(t->num_frames());
    Target tg;
    tg.file = spec.file;
    tg.name = name;
    tg.trial = coordinates(*t, spec.from, frames);
    for (size_t f = 0; f < tg.trial.num_frames(); ++f)
      for (size_t m = 0; m < tg.trial.num_markers(); ++m) tg.own_missing += tg.trial.missing(f, m);
    const auto by_position = kJointsByPosition.find(spec.file);
    tg.joints_by_position = by_position != kJointsByPosition.end();
    for (int j = 0; j < 3; ++j) {
      std::string found;
      if (tg.joints_by_position) {
        if (marker_index(tg.trial, by_position->second[j]) >= 0) found = by_position->second[j];
      } else {
        for (const std::string& n : kJointNames[j])
          if (found.empty() && marker_index(tg.trial, n) >= 0) found = n;
      }
      tg.joint.push_back(found);
    }
    targets.push_back(std::move(tg));
  }
  const int nt = static_cast<int>(targets.size());

  // ------------------------------------------------------------ patterns
  std::vector<Pattern> patterns;
  std::string pattern_table;
  {
    std::string saved;
    std::swap(saved, g_out);
    say("| pattern source | frames (cropped of file) | markers with gaps | never measured | gaps "
        "| missing | median gap | longest gap |\n|---|---|---|---|---|---|---|---|\n");
    for (const char* f : kPatternFiles) {
      if (!selected(pattern_filter, f)) continue;
      Result<Trial> t = load(f);
      if (!t) {
        say("| %s | not read: %s | | | | | | |\n", f, t.error().c_str());
        continue;
      }
      Pattern p = pattern_of(f, *t);
      size_t labelled = 0;
      for (const std::string& name : t->markers) labelled += !unlabelled(name);
      std::vector<int> lengths;
      long missing = 0;
      for (const auto& gaps : p.markers)
        for (const Gap& g : gaps) lengths.push_back(g.length()), missing += g.length();
      std::sort(lengths.begin(), lengths.end());
      say("| %s | %d of %d | %zu of %zu | %d | %zu | %.1f%% | %d | %d |\n", f, p.frames,
          p.source_frames, p.markers.size(), labelled, p.never, lengths.size(),
          100.0 * missing / (static_cast<double>(p.frames) * labelled),
          lengths.empty() ? 0 : lengths[lengths.size() / 2], lengths.empty() ? 0 : lengths.back());
      if (!p.markers.empty()) patterns.push_back(std::move(p));
    }
    std::swap(saved, g_out);
    pattern_table = saved;
  }
  const int np = static_cast<int>(patterns.size());

  const std::vector<MultiMethod> methods = {
      {"linear", options_for(Method::Linear)},
      {"spline", options_for(Method::Spline)},
      {"pca (R2)", options_for(Method::Pca)},
      {"pca (R1)", options_for(Method::Pca, Strategy::R1), false},
      {"rigid", options_for(Method::Rigid)},
      {"pattern", options_for(Method::Pattern)},
      {"local", options_for(Method::Local)},
      {"blend", options_for(Method::Blend)},
      {"auto", options_for(Method::Auto)}};
  const int nm = static_cast<int>(methods.size());
  const int auto_m = nm - 1;  // the singles are 0 .. nm - 2
  int pca_m = 2, local_m = 6, blend_m = 7;

  std::vector<Scenario> scenarios;
  for (int t = 0; t < nt; ++t)
    for (int p = 0; p < np; ++p)
      for (unsigned s = 1; s <= static_cast<unsigned>(kSeeds); ++s) scenarios.push_back({t, p, s});
  const int ns = static_cast<int>(scenarios.size());
  auto seed_of = [&](const Scenario& sc) { return sc.seed * 1000u + sc.pattern * 10u + sc.target; };
  // GAPLESS_BENCH_DUMP=DIR: each scenario's gapped trial and each target's
  // truth as TRC (t<target>_p<pattern>_s<seed>.trc, t<target>_truth.trc),
  // to look at one gap with the CLI.
  const char* dump = std::getenv("GAPLESS_BENCH_DUMP");
  auto dump_trc = [&](const Trial& t, const std::string& name) {
    Trial c = t;
    c.frame_numbers.resize(c.num_frames());
    c.times.resize(c.num_frames());
    for (size_t f = 0; f < c.num_frames(); ++f)
      c.frame_numbers[f] = static_cast<double>(f + 1), c.times[f] = f / c.rate;
    const std::string path = std::string(dump) + "/" + name;
    if (Result<std::string> text = write_trc(c))
      std::ofstream(path, std::ios::binary) << *text;
    else
      std::fprintf(stderr, "GAPLESS_BENCH_DUMP: %s: %s\n", path.c_str(), text.error().c_str());
  };
  if (dump)
    for (int t = 0; t < nt; ++t) dump_trc(targets[t].trial, "t" + std::to_string(t) + "_truth.trc");
  std::vector<Removed> removed(ns);
  for (int i = 0; i < ns; ++i) {
    const Scenario& sc = scenarios[i];
    const Trial gapped =
        impose(targets[sc.target].trial, patterns[sc.pattern], seed_of(sc), &removed[i]);
    if (dump)
      dump_trc(gapped, "t" + std::to_string(sc.target) + "_p" + std::to_string(sc.pattern) +
                           "_s" + std::to_string(sc.seed) + ".trc");
  }

  // ------------------------------------------------------------ paper protocol (unseen)
  const std::vector<MultiMethod> paper_m = {
      {"pca (R2)", options_for(Method::Pca)},    {"local", options_for(Method::Local)},
      {"blend", options_for(Method::Blend)},     {"rigid", options_for(Method::Rigid)},
      {"pattern", options_for(Method::Pattern)}, {"auto", options_for(Method::Auto)}};
  const int npm = static_cast<int>(paper_m.size());
  const int kKeepPct[] = {10, 50, 90};
  std::vector<PaperRun> paper_runs;
  for (int t = 0; t < nt; ++t) {
    if (targets[t].file == kBalance) continue;
    for (int j = 0; j < 3; ++j) {
      if (targets[t].joint[j].empty()) continue;
      for (int k : kKeepPct) {
        PaperRun r;
        r.target = t, r.joint = j, r.keep_pct = k;
        r.ev.resize(npm);
        r.ok.assign(npm, false);
        paper_runs.push_back(std::move(r));
      }
    }
  }
  const int npr = static_cast<int>(paper_runs.size());

  // ------------------------------------------------------------ jobs
  // kind 0: scenario x method; 1: auto with validation seed 2..5 on the
  // seed-1 scenarios; 2: paper protocol run x method.
  struct Job {
    int kind, a, b;
    double cost;
  };
  std::vector<Job> jobs;
  auto size_of = [&](int t) {
    return static_cast<double>(targets[t].trial.num_frames()) * targets[t].trial.num_markers();
  };
  auto weight = [](Method m) {
    return m == Method::Auto ? 6.0 : (m == Method::Local || m == Method::Blend) ? 3.0 : 1.0;
  };
  for (int s = 0; s < ns; ++s)
    for (int m = 0; m < nm; ++m)
      jobs.push_back({0, s, m, size_of(scenarios[s].target) * weight(methods[m].o.method)});
  if (stability)
    for (int s = 0; s < ns; ++s)
      if (scenarios[s].seed == 1)
        for (int v = 2; v <= kValidationSeeds; ++v)
          jobs.push_back({1, s, v, size_of(scenarios[s].target) * weight(Method::Auto)});
  for (int r = 0; r < npr; ++r)
    for (int m = 0; m < npm; ++m)
      jobs.push_back({2, r, m, 0.3 * size_of(paper_runs[r].target) * weight(paper_m[m].o.method)});
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const Job& x, const Job& y) { return x.cost > y.cost; });

  std::vector<std::vector<float>> err(ns * nm);
  std::vector<double> seconds(ns * nm, 0);
  std::vector<FillReport> auto_report(ns);
  std::vector<std::vector<float>> stab_err(ns * kValidationSeeds);
  std::vector<std::map<std::string, int>> why(ns * nm);
  auto to_float = [](const std::vector<double>& v) {
    return std::vector<float>(v.begin(), v.end());
  };
  std::atomic<int> done{0};
  const int total_jobs = static_cast<int>(jobs.size());
  const auto started = std::chrono::steady_clock::now();
  parallel_for(total_jobs, [&](int j) {
    const Job& job = jobs[j];
    if (job.kind == 2) {
      PaperRun& r = paper_runs[job.a];
      const Trial& t = targets[r.target].trial;
      const int keep = static_cast<int>(std::lround(r.keep_pct / 100.0 * t.num_frames()));
      Result<Evaluation> e =
          evaluate_deletion(t, targets[r.target].joint[r.joint], keep, paper_m[job.b].o);
      if (e)
        r.ev[job.b] = std::move(*e), r.ok[job.b] = true;
      else
        std::fprintf(stderr, "paper protocol on %s: %s\n", targets[r.target].name.c_str(),
                     e.error().c_str());
    } else {
      const int s = job.a;
      const Scenario& sc = scenarios[s];
      const Trial& truth = targets[sc.target].trial;
      const Trial gapped = impose(truth, patterns[sc.pattern], seed_of(sc), nullptr);
      if (job.kind == 1) {
        FillOptions o = options_for(Method::Auto);
        o.seed = job.b;
        stab_err[s * kValidationSeeds + job.b - 1] =
            to_float(errors_after_fill(truth, gapped, removed[s], o));
      } else {
        const int m = job.b, i = s * nm + m;
        const auto t0 = std::chrono::steady_clock::now();
        FillReport report;
        err[i] = to_float(errors_after_fill(truth, gapped, removed[s], methods[m].o, &report));
        for (const GapResult& g : report.gaps) {
          if (g.filled) continue;
          std::string r;
          const std::string prefix = "not filled: ";
          for (char c : g.reason.substr(g.reason.rfind(prefix, 0) == 0 ? prefix.size() : 0))
            if (!std::isdigit(static_cast<unsigned char>(c)))
              r += c;
            else if (r.empty() || r.back() != 'N')
              r += 'N';
          ++why[i][r];
        }
        if (m == auto_m) auto_report[s] = std::move(report);
        seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
    }
    const int d = ++done;
    if (d % 50 == 0 || d == total_jobs)
      std::fprintf(
          stderr, "  section 3: %d of %d fills (%.0f s)\n", d, total_jobs,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  });
  if (stability)
    for (int s = 0; s < ns; ++s)
      if (scenarios[s].seed == 1) stab_err[s * kValidationSeeds] = err[s * nm + auto_m];

  // Per scenario and gap: the removed samples of the gap.
  std::vector<std::vector<std::vector<int>>> gap_samples(ns);
  for (int s = 0; s < ns; ++s) {
    gap_samples[s].resize(removed[s].gaps.size());
    for (size_t k = 0; k < removed[s].samples.size(); ++k)
      gap_samples[s][removed[s].gap[k]].push_back(static_cast<int>(k));
  }
  // Mean over a gap's samples; *complete: every sample filled.
  auto gap_mean = [](const std::vector<float>& e, const std::vector<int>& idx, bool* complete) {
    double sum = 0;
    int n = 0;
    for (int k : idx)
      if (std::isfinite(e[k])) sum += e[k], ++n;
    if (complete) *complete = n == static_cast<int>(idx.size()) && n > 0;
    return n ? sum / n : kNaN;
  };
  // Auto's report entry per removed gap.
  std::vector<std::vector<const GapResult*>> auto_gap(ns);
  for (int s = 0; s < ns; ++s) {
    auto_gap[s].assign(removed[s].gaps.size(), nullptr);
    for (size_t gi = 0; gi < removed[s].gaps.size(); ++gi)
      for (const GapResult& g : auto_report[s].gaps)
        if (g.gap.marker == removed[s].gaps[gi].marker && g.gap.start == removed[s].gaps[gi].start)
          auto_gap[s][gi] = &g;
  }
  auto mm_of = [&](int s) { return mm_per_unit(targets[scenarios[s].target].trial.units); };

  // GAPLESS_BENCH_GAPS=FILE: one CSV row per removed gap (auto's outcome and
  // per-candidate estimates, every method's actual mean), for analysis.
  if (const char* gaps_csv = std::getenv("GAPLESS_BENCH_GAPS")) {
    // auto's candidates, whose estimates each row gives.
    constexpr Method kCandidates[] = {Method::Linear, Method::Spline, Method::Pca, Method::Rigid,
                                      Method::Pattern, Method::Local, Method::Blend};
    std::FILE* f = std::fopen(gaps_csv, "w");
    if (!f) {
      std::fprintf(stderr, "cannot write %s\n", gaps_csv);
    } else {
      std::fprintf(f, "target,pattern,seed,marker,start,length,where,measured,filled,method,"
                      "expected,over_limit,out_of_range,reason,warnings");
      for (int m = 0; m < nm; ++m) std::fprintf(f, ",actual:%s", methods[m].name.c_str());
      for (Method c : kCandidates)
        std::fprintf(f, ",est:%s,sims:%s,len:%s", method_name(c), method_name(c), method_name(c));
      std::fprintf(f, "\n");
      for (int s = 0; s < ns; ++s) {
        const Target& tg = targets[scenarios[s].target];
        for (size_t gi = 0; gi < removed[s].gaps.size(); ++gi) {
          const Gap& gap = removed[s].gaps[gi];
          int gone = 0;
          for (const auto& sm : removed[s].samples) gone += sm.second == gap.marker;
          const GapResult* g = auto_gap[s][gi];
          auto field = [](std::string s) {  // one CSV field, no quoting needed
            for (char& c : s)
              if (c == ',' || c == '\n' || c == '"') c = ';';
            return s;
          };
          const std::string reason = field(g ? g->reason : "?");
          std::string joined;
          if (g)
            for (const std::string& w : g->warnings) joined += (joined.empty() ? "" : "|") + w;
          const std::string warnings = field(joined);
          std::fprintf(f, "%s,%s,%u,%s,%d,%d,%s,%ld,%d,%s,%.4g,%d,%d,%s,%s", tg.name.c_str(),
                       patterns[scenarios[s].pattern].name.c_str(), scenarios[s].seed,
                       tg.trial.markers[gap.marker].c_str(), gap.start, gap.length(),
                       where_of(gap), static_cast<long>(tg.trial.num_frames()) - gone,
                       g && g->filled, g ? method_name(g->method) : "?",
                       g ? g->expected_mean * mm_of(s) : kNaN, g && g->over_limit,
                       g && g->out_of_range, reason.c_str(), warnings.c_str());
          for (int m = 0; m < nm; ++m) {
            bool complete = false;
            const double e = gap_mean(err[s * nm + m], gap_samples[s][gi], &complete);
            std::fprintf(f, ",%.4g", complete ? e : kNaN);
          }
          for (Method c : kCandidates) {
            const MethodScore* sc = nullptr;
            if (g)
              for (const MethodScore& x : g->expected)
                if (x.method == c) sc = &x;
            if (sc && sc->simulated > 0)
              std::fprintf(f, ",%.4g,%d,%d", sc->mean_error * mm_of(s), sc->simulated,
                           sc->length);
            else
              std::fprintf(f, ",nan,0,0");
          }
          std::fprintf(f, "\n");
        }
      }
      std::fclose(f);
    }
  }

  // Summary figures (the targets), gathered along the way.
  double worst_target_ratio = -1, worst_bin_ratio = -1;
  std::string worst_target_where, worst_bin_where;
  double worst_target_ratio_r2 = -1, worst_bin_ratio_r2 = -1;  // pca R1 left out
  std::string worst_target_where_r2, worst_bin_where_r2;
  int target_pairs = 0, target_pairs_over = 0, bin_pairs = 0, bin_pairs_over = 0;
  constexpr long kMinRatioSamples = 100;

  // ------------------------------------------------------------ targets & patterns tables
  say("## 3. Real gap patterns imposed on gap-free trials\n\n");
  const size_t summary_at = g_out.size();  // the summary goes here
  say("### Targets and patterns\n\n"
      "Targets: gap-free trials of the data dir, two of them also as short crops (0-based "
      "frames, inclusive), since short trials broke auto. Only samples the target measured "
      "are deleted and scored. The paper-protocol markers (knee / shoulder / wrist, as the "
      "paper's LKNE / LSHO / LWRA) are found by name; btk/Dance.c3d has generic labels "
      "(Channel###), so its markers were chosen by position in its rigid marker clusters "
      "(see bench_accuracy.cpp).\n\n"
      "| target | markers | frames | rate Hz | units | missing samples | knee | shoulder | wrist "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (const Target& t : targets) {
    say("| %s | %zu | %zu | %.2f | %s | %ld |", t.name.c_str(), t.trial.num_markers(),
        t.trial.num_frames(), t.trial.rate, t.trial.units.c_str(), t.own_missing);
    for (int j = 0; j < 3; ++j)
      say(" %s |", t.file == kBalance     ? "(section 1)"
                   : t.joint[j].empty()   ? "not found"
                   : t.joints_by_position ? (t.joint[j] + " (by position)").c_str()
                                          : t.joint[j].c_str());
    say("\n");
  }
  say("\nGap patterns (each imposed with %d seeds on every target; a pattern longer than the "
      "target contributes a random window of the target's length, a shorter one keeps its gap "
      "lengths with starts scaled; edge gaps stay at the edges). \"never measured\": labels "
      "with no sample at all, which are not occlusions and are left out; "
      "btk/FunctionalWalk.c3d has only those (its 42 other markers are complete), so it "
      "imposes nothing.\n\n%s\n",
      kSeeds, pattern_table.c_str());
  say("Methods: every method with its default options (auto: validation seed 1); %d scenarios "
      "(%d targets × %d patterns × %d seeds). Errors: Euclidean distance in mm to the measured "
      "(deleted) position.\n\n",
      ns, nt, np, kSeeds);

  // ------------------------------------------------------------ per-target tables
  std::vector<std::vector<Ratio>> ratio_all(nt + 1, std::vector<Ratio>(nm * 5));
  for (int t = 0; t <= nt; ++t) {
    std::vector<Tally> all(nm), common(nm), bins(nm * 4);
    for (Tally& a : all) a.keep = true;
    std::vector<Ratio>& ratio = ratio_all[t];  // [single][bin 0-3, 4 = all]
    std::vector<double> secs(nm, 0);
    std::vector<std::pair<double, std::pair<int, size_t>>> worst(nm, {-1.0, {0, 0}});
    int count = 0;
    for (int s = 0; s < ns; ++s) {
      if (t < nt && scenarios[s].target != t) continue;
      ++count;
      for (size_t k = 0; k < removed[s].samples.size(); ++k) {
        bool everyone = true;
        for (int m = 0; m < nm; ++m)
          if (methods[m].in_common) everyone = everyone && std::isfinite(err[s * nm + m][k]);
        const int b = bin_of(removed[s].gap_length[k]);
        const double ea = err[s * nm + auto_m][k];
        for (int m = 0; m < nm; ++m) {
          const double e = err[s * nm + m][k];
          all[m].add(e);
          bins[m * 4 + b].add(e);
          if (everyone) common[m].add(e);
          if (std::isfinite(e) && e > worst[m].first) worst[m] = {e, {s, k}};
          if (m != auto_m) ratio[m * 5 + b].add(ea, e), ratio[m * 5 + 4].add(ea, e);
        }
      }
      for (int m = 0; m < nm; ++m) secs[m] += seconds[s * nm + m];
    }
    if (t < nt)
      say("### Target %s (%zu markers, %zu frames): %d scenarios\n\n", targets[t].name.c_str(),
          targets[t].trial.num_markers(), targets[t].trial.num_frames(), count);
    else
      say("### All targets pooled: %d scenarios\n\n", count);
    say("Removed samples: %ld (by gap length ≤ 10: %ld, 11–50: %ld, 51–200: %ld, > 200: "
        "%ld); samples every method except pca R1 filled: %ld.\n\n",
        all[0].removed, bins[0].removed, bins[1].removed, bins[2].removed, bins[3].removed,
        common[0].removed);
    say("| method | filled | mean mm | median mm | max mm | mean on common | ≤ 10 | 11–50 "
        "| 51–200 | > 200 | fill s |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int m = 0; m < nm; ++m) {
      say("| %s | %s | %s | %s | %s | %s |", methods[m].name.c_str(), all[m].share().c_str(),
          all[m].mean().c_str(), all[m].median().c_str(),
          all[m].filled ? fmt(all[m].max, "%.1f").c_str() : "–",
          methods[m].in_common ? common[m].mean().c_str() : "(not in set)");
      for (int b = 0; b < 4; ++b)
        say(" %s (%s) |", bins[m * 4 + b].mean().c_str(), bins[m * 4 + b].share().c_str());
      say(" %.1f |\n", secs[m]);
    }
    say("\nBins: mean error in mm (share of the bin's samples filled). \"Common\": the "
        "samples every method but pca R1 filled.\n\n");
    say("auto / single method on the samples both fill: ratio of the mean errors (auto mm / "
        "single mm); the target is ≤ 1.00 over all bins and ≤ 1.10 per bin.\n\n"
        "| auto / … | all | ≤ 10 | 11–50 | 51–200 | > 200 | samples both fill |\n"
        "|---|---|---|---|---|---|---|\n");
    for (int m = 0; m < auto_m; ++m) {
      say("| %s | %s |", methods[m].name.c_str(), ratio[m * 5 + 4].cell().c_str());
      for (int b = 0; b < 4; ++b) say(" %s |", ratio[m * 5 + b].cell().c_str());
      say(" %ld |\n", ratio[m * 5 + 4].n);
      if (t == nt) continue;
      const Ratio& r = ratio[m * 5 + 4];
      const bool r1 = methods[m].o.method == Method::Pca && methods[m].o.strategy == Strategy::R1;
      if (r.n >= kMinRatioSamples && !r1 && r.value() > worst_target_ratio_r2)
        worst_target_ratio_r2 = r.value(),
        worst_target_where_r2 = "auto / " + methods[m].name + ", " + targets[t].name;
      if (r.n >= kMinRatioSamples) {
        ++target_pairs;
        target_pairs_over += r.value() > 1.0;
        if (r.value() > worst_target_ratio)
          worst_target_ratio = r.value(),
          worst_target_where = "auto / " + methods[m].name + ", " + targets[t].name;
      }
      for (int b = 0; b < 4; ++b) {
        const Ratio& rb = ratio[m * 5 + b];
        if (rb.n < kMinRatioSamples) continue;
        if (!r1 && rb.value() > worst_bin_ratio_r2)
          worst_bin_ratio_r2 = rb.value(),
          worst_bin_where_r2 =
              "auto / " + methods[m].name + ", " + targets[t].name + ", " + kBinNames[b];
        ++bin_pairs;
        bin_pairs_over += rb.value() > 1.10;
        if (rb.value() > worst_bin_ratio)
          worst_bin_ratio = rb.value(), worst_bin_where = "auto / " + methods[m].name + ", " +
                                                          targets[t].name + ", " + kBinNames[b];
      }
    }
    say("\nLargest error per method:\n\n");
    for (int m = 0; m < nm; ++m) {
      if (worst[m].first < 0) continue;
      const int s = worst[m].second.first;
      const size_t k = worst[m].second.second;
      const auto [f, mk] = removed[s].samples[k];
      int gone = 0;
      for (const auto& sm : removed[s].samples) gone += sm.second == mk;
      const Target& tg = targets[scenarios[s].target];
      say("- %s: %.0f mm at frame %d of %s (gap of %d frames; marker measured in %ld frames; "
          "pattern %s, seed %u)\n",
          methods[m].name.c_str(), worst[m].first, f, tg.trial.markers[mk].c_str(),
          removed[s].gap_length[k], static_cast<long>(tg.trial.num_frames()) - gone,
          patterns[scenarios[s].pattern].name.c_str(), scenarios[s].seed);
      if (m != auto_m) continue;
      const GapResult* g = auto_gap[s][removed[s].gap[k]];
      if (!g) continue;
      const MethodScore* sc = chosen_score(*g);
      if (sc)
        say("  (auto chose %s; self-validation expected mean %.1f / max %.1f mm from %d "
            "simulated gaps of %d frames)\n",
            method_name(g->method), sc->mean_error * mm_of(s), sc->max_error * mm_of(s),
            sc->simulated, sc->length);
      else
        say("  (auto chose %s with no estimate)\n", method_name(g->method));
    }
    say("\n");
  }

  // ------------------------------------------------------------ coverage
  say("### Coverage\n\n"
      "Share of the deleted samples auto fills, and of the samples pca (R2) fills with an "
      "actual error under 10 mm (the target: ≥ 95 %% of each).\n\n"
      "| target | deleted | auto fills | pca fills | pca < 10 mm | auto fills of those | "
      "auto fills, pca does not | some single method fills | auto fills of those |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  double worst_cov10 = 101, cov_all_pooled = kNaN, cov10_pooled = kNaN, cov_any_pooled = kNaN;
  std::string worst_cov10_where;
  for (int t = 0; t <= nt; ++t) {
    long deleted = 0, auto_f = 0, pca_f = 0, pca10 = 0, auto_of10 = 0, auto_only = 0, any = 0,
         auto_of_any = 0;
    for (int s = 0; s < ns; ++s) {
      if (t < nt && scenarios[s].target != t) continue;
      for (size_t k = 0; k < removed[s].samples.size(); ++k) {
        const double ea = err[s * nm + auto_m][k], ep = err[s * nm + pca_m][k];
        ++deleted;
        auto_f += std::isfinite(ea), pca_f += std::isfinite(ep);
        if (std::isfinite(ep) && ep < 10) ++pca10, auto_of10 += std::isfinite(ea);
        auto_only += std::isfinite(ea) && !std::isfinite(ep);
        bool some = false;
        for (int m = 0; m < auto_m; ++m) some = some || std::isfinite(err[s * nm + m][k]);
        any += some, auto_of_any += some && std::isfinite(ea);
      }
    }
    const double c10 = pca10 ? 100.0 * auto_of10 / pca10 : kNaN;
    say("| %s | %ld | %.1f%% | %.1f%% | %ld | %s | %ld | %.1f%% | %s |\n",
        t < nt ? targets[t].name.c_str() : "all pooled", deleted,
        deleted ? 100.0 * auto_f / deleted : 0.0, deleted ? 100.0 * pca_f / deleted : 0.0, pca10,
        fmt(c10, "%.1f%%").c_str(), auto_only, deleted ? 100.0 * any / deleted : 0.0,
        fmt(any ? 100.0 * auto_of_any / any : kNaN, "%.1f%%").c_str());
    if (t == nt) cov_any_pooled = any ? 100.0 * auto_of_any / any : kNaN;
    if (t < nt && std::isfinite(c10) && c10 < worst_cov10)
      worst_cov10 = c10, worst_cov10_where = targets[t].name;
    if (t == nt) cov_all_pooled = deleted ? 100.0 * auto_f / deleted : kNaN, cov10_pooled = c10;
  }
  say("\n");

  // ------------------------------------------------------------ calibration
  // Per target x bin, plus pooled rows; the paper protocol apart.
  std::vector<Calibration> cal((nt + 1) * 5);  // [target or pooled][bin 0-3, 4 = all]
  for (int s = 0; s < ns; ++s) {
    for (size_t gi = 0; gi < removed[s].gaps.size(); ++gi) {
      const GapResult* g = auto_gap[s][gi];
      bool complete = false;
      const double actual = gap_mean(err[s * nm + auto_m], gap_samples[s][gi], &complete);
      if (!g || !g->filled || !std::isfinite(actual)) continue;
      const MethodScore* sc = chosen_score(*g);
      const double expected = sc ? sc->mean_error * mm_of(s) : kNaN;
      const int n = static_cast<int>(gap_samples[s][gi].size());
      const int b = bin_of(removed[s].gaps[gi].length());
      for (int t : {scenarios[s].target, nt})
        for (int bb : {b, 4}) cal[t * 5 + bb].add(actual, expected, n);
    }
  }
  Calibration paper_cal;
  for (const PaperRun& r : paper_runs) {
    const Evaluation& e = r.ev[npm - 1];
    if (!r.ok[npm - 1] || e.compared == 0) continue;
    for (const GapResult& g : e.report.gaps) {
      if (!g.filled) continue;
      const MethodScore* sc = chosen_score(g);
      paper_cal.add(e.mean_euclid,
                    sc ? sc->mean_error * mm_per_unit(targets[r.target].trial.units) : kNaN,
                    e.compared);
    }
  }
  say("### Calibration of auto's expected error\n\n"
      "Per filled gap: the actual mean error against the expected mean of the method auto "
      "chose (its self-validation score; in mm). \"within\": actual within 0.5×–2× of "
      "expected (target ≥ 80 %% of the gaps); \"± 0.1 mm\": within that band widened by "
      "0.1 mm on each side (a miss no use of the data would notice, as an expected 0.02 mm "
      "against an actual 0.0001 mm where the target trial itself was interpolated; a "
      "diagnostic, not the target); \"> 3× + 2 mm\": share of the filled samples "
      "that lie in gaps whose actual mean exceeds 3 × expected + 2 mm (target ≤ 1 %%). Gaps "
      "auto filled with a method that has no estimate are counted apart.\n\n"
      "| target | filled gaps | with estimate | within 0.5×–2× | within ± 0.1 mm | actual > 2× "
      "expected | actual < 0.5× expected | samples in gaps > 3× + 2 mm | median actual / "
      "expected | no estimate: gaps (samples) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  auto cal_row = [&](const std::string& name, Calibration& c) {
    say("| %s | %d | %d | %s | %s | %s | %s | %s | %s | %d (%ld) |\n", name.c_str(), c.gaps,
        c.estimated, fmt(c.within_share(), "%.1f%%").c_str(),
        fmt(c.within_slack_share(), "%.1f%%").c_str(),
        fmt(c.estimated ? 100.0 * c.under / c.estimated : kNaN, "%.1f%%").c_str(),
        fmt(c.estimated ? 100.0 * c.over / c.estimated : kNaN, "%.1f%%").c_str(),
        fmt(c.bad_share(), "%.2f%%").c_str(), c.median_ratio().c_str(), c.unestimated,
        c.unestimated_samples);
  };
  for (int t = 0; t <= nt; ++t)
    cal_row(t < nt ? targets[t].name : std::string("all pooled"), cal[t * 5 + 4]);
  cal_row("paper protocol (below)", paper_cal);
  say("\nPer gap-length bin (all targets pooled):\n\n"
      "| gap length | filled gaps | with estimate | within 0.5×–2× | within ± 0.1 mm | actual > "
      "2× expected | actual < 0.5× expected | samples in gaps > 3× + 2 mm | median actual / "
      "expected | no estimate: gaps (samples) |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int b = 0; b < 4; ++b) cal_row(kBinNames[b], cal[nt * 5 + b]);
  say("\nPer target and bin: within 0.5×–2× · samples in gaps > 3× + 2 mm (filled gaps with "
      "an estimate):\n\n| target | ≤ 10 | 11–50 | 51–200 | > 200 |\n|---|---|---|---|---|\n");
  for (int t = 0; t < nt; ++t) {
    say("| %s |", targets[t].name.c_str());
    for (int b = 0; b < 4; ++b) {
      const Calibration& c = cal[t * 5 + b];
      if (!c.estimated)
        say(" – |");
      else
        say(" %s · %s (%d) |", fmt(c.within_share(), "%.0f%%").c_str(),
            fmt(c.bad_share(), "%.1f%%").c_str(), c.estimated);
    }
    say("\n");
  }
  say("\n");

  // ------------------------------------------------------------ fills over 50 mm
  struct BadGap {
    int s;
    size_t gi;
    double actual;
  };
  std::vector<BadGap> bad_auto;
  say("### Filled gaps with an actual mean error above 50 mm\n\n"
      "Filled gaps (all samples filled) whose actual mean error exceeds 50 mm, per method "
      "(target: none for auto); in brackets the gaps the method filled.\n\n| target |");
  for (int m = 0; m < nm; ++m) say(" %s |", methods[m].name.c_str());
  say("\n|---|");
  for (int m = 0; m < nm; ++m) say("---|");
  say("\n");
  int auto_over50 = 0, auto_filled_gaps = 0;
  for (int t = 0; t <= nt; ++t) {
    std::vector<int> over(nm, 0), filled(nm, 0);
    for (int s = 0; s < ns; ++s) {
      if (t < nt && scenarios[s].target != t) continue;
      for (size_t gi = 0; gi < removed[s].gaps.size(); ++gi)
        for (int m = 0; m < nm; ++m) {
          bool complete = false;
          const double e = gap_mean(err[s * nm + m], gap_samples[s][gi], &complete);
          if (!complete) continue;
          ++filled[m];
          if (e > 50) {
            ++over[m];
            if (m == auto_m && t == nt) bad_auto.push_back({s, gi, e});
          }
        }
    }
    say("| %s |", t < nt ? targets[t].name.c_str() : "all pooled");
    for (int m = 0; m < nm; ++m) say(" %d (%d) |", over[m], filled[m]);
    say("\n");
    if (t == nt) auto_over50 = over[auto_m], auto_filled_gaps = filled[auto_m];
  }
  // The worst per target x pattern (the very worst are all of one kind).
  std::sort(bad_auto.begin(), bad_auto.end(), [&](const BadGap& a, const BadGap& b) {
    const Scenario &x = scenarios[a.s], &y = scenarios[b.s];
    if (x.target != y.target) return x.target < y.target;
    if (x.pattern != y.pattern) return x.pattern < y.pattern;
    return a.actual > b.actual;
  });
  std::vector<BadGap> listed;
  std::vector<int> listed_count;
  for (const BadGap& b : bad_auto) {
    if (!listed.empty() && scenarios[listed.back().s].target == scenarios[b.s].target &&
        scenarios[listed.back().s].pattern == scenarios[b.s].pattern) {
      ++listed_count.back();
      continue;
    }
    listed.push_back(b), listed_count.push_back(1);
  }
  say("\nauto's worst gap per target and pattern (\"gaps\": how many of that pair's gaps are "
      "above 50 mm; \"measured\": frames the marker is measured in that scenario; "
      "\"expected\": the chosen method's expected mean from N simulated gaps of L frames; "
      "the last columns: the same gap's actual mean with single methods, – where it left the "
      "gap unfilled):\n\n"
      "| target | pattern, seed | gaps | marker | frames (length) | where | measured | auto "
      "chose | expected mm (N × L) | actual mm | pca | local | blend | best single |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < listed.size(); ++i) {
    const int s = listed[i].s;
    const size_t gi = listed[i].gi;
    const Gap& gap = removed[s].gaps[gi];
    const Target& tg = targets[scenarios[s].target];
    int gone = 0;
    for (const auto& sm : removed[s].samples) gone += sm.second == gap.marker;
    const GapResult* g = auto_gap[s][gi];
    const MethodScore* sc = g ? chosen_score(*g) : nullptr;
    std::string best = "–";
    double best_e = kNaN;
    for (int m = 0; m < auto_m; ++m) {
      bool complete = false;
      const double e = gap_mean(err[s * nm + m], gap_samples[s][gi], &complete);
      if (complete && !(e >= best_e)) best_e = e, best = methods[m].name;
    }
    auto single = [&](int m) {
      bool complete = false;
      const double e = gap_mean(err[s * nm + m], gap_samples[s][gi], &complete);
      return complete ? fmt(e, "%.1f") : std::string("–");
    };
    say("| %s | %s, %u | %d | %s | %d–%d (%d) | %s | %ld | %s | %s | %.1f | %s | %s | %s | %s "
        "%s |\n",
        tg.name.c_str(), patterns[scenarios[s].pattern].name.c_str(), scenarios[s].seed,
        listed_count[i], tg.trial.markers[gap.marker].c_str(), gap.start, gap.end, gap.length(),
        where_of(gap), static_cast<long>(tg.trial.num_frames()) - gone,
        g ? method_name(g->method) : "?",
        sc ? (fmt(sc->mean_error * mm_of(s), "%.1f") + " (" + std::to_string(sc->simulated) +
              " × " + std::to_string(sc->length) + ")")
                 .c_str()
           : "none",
        listed[i].actual, single(pca_m).c_str(), single(local_m).c_str(), single(blend_m).c_str(),
        best.c_str(), fmt(best_e, "%.1f").c_str());
  }
  say("\n");

  // ------------------------------------------------------------ where auto goes wrong
  // Per gap auto filled: the best single method that filled the whole gap
  // (an oracle); auto's excess = samples x (auto mean - best mean).
  struct Why {
    int gaps = 0, wrong = 0;
    double excess = 0, samples = 0, auto_sum = 0, best_sum = 0;
    std::map<std::string, int> better;
  };
  std::map<std::string, Why> by_choice, by_situation, by_cause;
  long pca_no_estimate = 0, local_no_estimate = 0, blend_no_estimate = 0, total_no_estimate = 0,
       total_fills_alone = 0, paper_no_estimate = 0, paper_fills_alone = 0;
  double total_excess = 0, oracle_sum = 0, auto_sum_all = 0, oracle_n = 0;
  for (int s = 0; s < ns; ++s)
    for (size_t gi = 0; gi < removed[s].gaps.size(); ++gi) {
      const GapResult* g = auto_gap[s][gi];
      bool complete = false;
      const double ea = gap_mean(err[s * nm + auto_m], gap_samples[s][gi], &complete);
      if (!g || !g->filled || !complete) continue;
      double best_e = kNaN;
      std::string best;
      for (int m = 0; m < auto_m; ++m) {
        bool c = false;
        const double e = gap_mean(err[s * nm + m], gap_samples[s][gi], &c);
        if (c && !(e >= best_e)) best_e = e, best = methods[m].name;
      }
      if (!std::isfinite(best_e)) continue;
      const double n = static_cast<double>(gap_samples[s][gi].size());
      int best_m = -1;
      for (int m = 0; m < auto_m; ++m)
        if (methods[m].name == best) best_m = m;
      const Gap& gap = removed[s].gaps[gi];
      const MethodScore* sc = chosen_score(*g);
      const bool wrong = ea > 2 * best_e && ea > best_e + 2;
      const double excess = n * std::max(0.0, ea - best_e);
      total_excess += excess, oracle_sum += n * best_e, auto_sum_all += n * ea, oracle_n += n;
      const std::string edge = gap.at_start || gap.at_end ? "edge gap" : "interior gap";
      const std::string est = !sc                         ? "no estimate"
                              : sc->length < gap.length() ? "estimated on shorter simulated gaps"
                                                          : "estimated at the gap's length";
      if (wrong) {
        // Why validation did not lead auto to the better method.
        const bool candidate = !(methods[best_m].o.method == Method::Pca &&
                                 methods[best_m].o.strategy == Strategy::R1);
        const MethodScore* bs = nullptr;
        for (const MethodScore& x : g->expected)
          if (candidate && x.method == methods[best_m].o.method && x.simulated > 0) bs = &x;
        const std::string cause =
            !candidate ? "the better method is not an auto candidate (pca R1)"
            : !bs      ? "the better method had no estimate for this gap"
            : !sc      ? "auto's pick had no estimate, the better method had one"
            : bs->mean_error < sc->mean_error
                ? "the better method had the lower estimate (the preference for the model "
                  "average kept auto's pick)"
                : "validation ranked the better method worse (estimates misleading)";
        Why& w = by_cause[cause];
        ++w.gaps, ++w.wrong, w.excess += excess, w.samples += n;
        w.auto_sum += n * ea, w.best_sum += n * best_e;
        ++w.better[best];
      }
      for (auto* table : {&by_choice, &by_situation}) {
        std::vector<std::string> keys;
        if (table == &by_choice)
          keys = {method_name(g->method)};
        else
          keys = {edge, est, std::string("length ") + kBinNames[bin_of(gap.length())]};
        for (const std::string& key : keys) {
          Why& w = (*table)[key];
          ++w.gaps, w.wrong += wrong, w.excess += excess, w.samples += n;
          w.auto_sum += n * ea, w.best_sum += n * best_e;
          if (wrong) ++w.better[best];
        }
      }
    }
  say("### Where auto's choice goes wrong\n\n"
      "Per gap auto filled, the best single method on that gap (the lowest actual mean "
      "among the single methods that filled all of it: an oracle). \"Wrong pick\": auto's "
      "actual mean is over 2× the best and over it by more than 2 mm. \"Share of excess\": "
      "share of auto's summed excess error over the oracle (samples × mm) in that row. Over "
      "all such gaps, auto's mean is %s mm and the oracle's %s mm.\n\n",
      fmt(oracle_n ? auto_sum_all / oracle_n : kNaN).c_str(),
      fmt(oracle_n ? oracle_sum / oracle_n : kNaN).c_str());
  std::vector<std::string> order_of_keys = {"interior gap", "edge gap",
                                            "estimated at the gap's length",
                                            "estimated on shorter simulated gaps", "no estimate"};
  for (const char* b : kBinNames) order_of_keys.push_back(std::string("length ") + b);
  auto why_table = [&](const char* head, std::map<std::string, Why>& table) {
    say("| %s | gaps | wrong picks | auto mean mm | oracle mean mm | share of excess | better "
        "method of the wrong picks |\n|---|---|---|---|---|---|---|\n",
        head);
    std::vector<std::string> keys;
    for (const std::string& k : order_of_keys)
      if (table.count(k)) keys.push_back(k);
    for (const auto& kv : table)
      if (std::find(keys.begin(), keys.end(), kv.first) == keys.end()) keys.push_back(kv.first);
    for (const std::string& key : keys) {
      Why& w = table[key];
      std::vector<std::pair<int, std::string>> order;
      for (const auto& [name, n] : w.better) order.push_back({-n, name});
      std::sort(order.begin(), order.end());
      std::string line;
      for (const auto& [n, name] : order)
        line += (line.empty() ? "" : ", ") + name + " " + std::to_string(-n);
      say("| %s | %d | %d | %s | %s | %s | %s |\n", key.c_str(), w.gaps, w.wrong,
          fmt(w.samples ? w.auto_sum / w.samples : kNaN).c_str(),
          fmt(w.samples ? w.best_sum / w.samples : kNaN).c_str(),
          fmt(total_excess > 0 ? 100.0 * w.excess / total_excess : kNaN, "%.1f%%").c_str(),
          line.c_str());
    }
    say("\n");
  };
  why_table("auto chose", by_choice);
  why_table("gap situation", by_situation);
  say("The wrong picks by cause (from auto's own per-candidate estimates for the gap):\n\n");
  why_table("cause", by_cause);

  // One candidate set: per single method, the gaps it fills when
  // run alone, and how many of those auto's report gives it no estimate for.
  say("Candidates without an estimate: per single method, the gaps it fills when run alone, "
      "and how many of them auto's report has no estimate for (no MethodScore with simulated "
      "> 0 for that method; the target is none).\n\n"
      "| method | gaps it fills alone | auto has no estimate for it | share | paper protocol: "
      "deletions it fills alone | auto has no estimate for it |\n|---|---|---|---|---|---|\n");
  for (int m = 0; m < auto_m; ++m) {
    if (methods[m].o.method == Method::Pca && methods[m].o.strategy == Strategy::R1) continue;
    long fills = 0, missing_estimate = 0;
    for (int s = 0; s < ns; ++s)
      for (size_t gi = 0; gi < removed[s].gaps.size(); ++gi) {
        bool complete = false;
        gap_mean(err[s * nm + m], gap_samples[s][gi], &complete);
        if (!complete) continue;
        ++fills;
        const GapResult* g = auto_gap[s][gi];
        bool has = false;
        if (g)
          for (const MethodScore& x : g->expected)
            has = has || (x.method == methods[m].o.method && x.simulated > 0);
        missing_estimate += !has;
      }
    long paper_fills = 0, paper_missing = 0;
    for (const PaperRun& r : paper_runs) {
      int pm = -1;
      for (int k = 0; k < npm; ++k)
        if (paper_m[k].name == methods[m].name) pm = k;
      if (pm < 0 || !r.ok[pm] || r.ev[pm].compared == 0 || r.ev[pm].unfilled > 0) continue;
      ++paper_fills;
      bool has = false;
      if (r.ok[npm - 1])
        for (const GapResult& g : r.ev[npm - 1].report.gaps)
          for (const MethodScore& x : g.expected)
            has = has || (x.method == methods[m].o.method && x.simulated > 0);
      paper_missing += !has;
    }
    const bool in_paper = std::any_of(paper_m.begin(), paper_m.end(), [&](const MultiMethod& p) {
      return p.name == methods[m].name;
    });
    say("| %s | %ld | %ld | %s | %s | %s |\n", methods[m].name.c_str(), fills, missing_estimate,
        fmt(fills ? 100.0 * missing_estimate / fills : kNaN, "%.1f%%").c_str(),
        in_paper ? std::to_string(paper_fills).c_str() : "– (an end gap)",
        in_paper ? std::to_string(paper_missing).c_str() : "");
    paper_no_estimate += paper_missing, paper_fills_alone += paper_fills;
    if (methods[m].o.method == Method::Pca) pca_no_estimate = missing_estimate;
    if (methods[m].o.method == Method::Local) local_no_estimate = missing_estimate;
    if (methods[m].o.method == Method::Blend) blend_no_estimate = missing_estimate;
    total_no_estimate += missing_estimate, total_fills_alone += fills;
  }
  say("\n");

  // ------------------------------------------------------------ stability
  double worst_vspread = -1, worst_ispread = -1;
  std::string worst_vspread_where, worst_ispread_where;
  auto spread = [](const std::vector<double>& v) {
    double lo = kNaN, hi = kNaN;
    for (double x : v)
      if (std::isfinite(x)) lo = !(x >= lo) ? x : lo, hi = !(x <= hi) ? x : hi;
    return lo > 0 ? 100.0 * (hi / lo - 1) : kNaN;
  };
  say("### Stability over seeds\n\n");
  if (stability) {
    say("Same imposed gaps (imposition seed 1, every pattern), auto run with validation seed "
        "(`--seed`) 1–5: auto's mean error per target (mm, on the samples it filled). Spread: "
        "largest / smallest − 1 (target ≤ 10 %%); also the share of the deleted samples filled "
        "(smallest–largest over the seeds) and the spread of the means on the samples all five "
        "runs fill.\n\n"
        "| target | seed 1 | seed 2 | seed 3 | seed 4 | seed 5 | spread | filled | spread on "
        "common |\n|---|---|---|---|---|---|---|---|---|\n");
    for (int t = 0; t < nt; ++t) {
      std::vector<double> means, common_means;
      std::vector<Tally> common(kValidationSeeds);
      double lo = kNaN, hi = kNaN;
      for (int v = 0; v < kValidationSeeds; ++v) {
        Tally tl;
        for (int s = 0; s < ns; ++s)
          if (scenarios[s].target == t && scenarios[s].seed == 1)
            for (float e : stab_err[s * kValidationSeeds + v]) tl.add(e);
        means.push_back(tl.mean_value());
        const double share = tl.removed ? 100.0 * tl.filled / tl.removed : kNaN;
        lo = !(share >= lo) ? share : lo, hi = !(share <= hi) ? share : hi;
      }
      for (int s = 0; s < ns; ++s) {
        if (scenarios[s].target != t || scenarios[s].seed != 1) continue;
        for (size_t k = 0; k < removed[s].samples.size(); ++k) {
          bool all = true;
          for (int v = 0; v < kValidationSeeds; ++v)
            all = all && std::isfinite(stab_err[s * kValidationSeeds + v][k]);
          if (!all) continue;
          for (int v = 0; v < kValidationSeeds; ++v)
            common[v].add(stab_err[s * kValidationSeeds + v][k]);
        }
      }
      for (const Tally& c : common) common_means.push_back(c.mean_value());
      const double sp = spread(means);
      say("| %s |", targets[t].name.c_str());
      for (double m : means) say(" %s |", fmt(m).c_str());
      say(" %s | %s–%s | %s |\n", fmt(sp, "%.0f%%").c_str(), fmt(lo, "%.1f%%").c_str(),
          fmt(hi, "%.1f%%").c_str(), fmt(spread(common_means), "%.0f%%").c_str());
      if (std::isfinite(sp) && sp > worst_vspread)
        worst_vspread = sp, worst_vspread_where = targets[t].name;
    }
    say("\n");
  }
  say("Imposition seeds 1–%d (different gaps each; auto with validation seed 1): mean error "
      "per target and seed (mm); the spreads of pca and blend show how much of it is the "
      "gaps, not auto's choice.\n\n| target |",
      kSeeds);
  for (int k = 1; k <= kSeeds; ++k) say(" auto, seed %d |", k);
  say(" auto spread | pca spread | blend spread |\n|---|");
  for (int k = 0; k < kSeeds + 3; ++k) say("---|");
  say("\n");
  for (int t = 0; t < nt; ++t) {
    std::vector<std::vector<double>> means(nm);
    for (int k = 1; k <= kSeeds; ++k)
      for (int m : {auto_m, pca_m, blend_m}) {
        Tally tl;
        for (int s = 0; s < ns; ++s)
          if (scenarios[s].target == t && static_cast<int>(scenarios[s].seed) == k)
            for (float e : err[s * nm + m]) tl.add(e);
        means[m].push_back(tl.mean_value());
      }
    say("| %s |", targets[t].name.c_str());
    for (double m : means[auto_m]) say(" %s |", fmt(m).c_str());
    const double sp = spread(means[auto_m]);
    say(" %s | %s | %s |\n", fmt(sp, "%.0f%%").c_str(), fmt(spread(means[pca_m]), "%.0f%%").c_str(),
        fmt(spread(means[blend_m]), "%.0f%%").c_str());
    if (std::isfinite(sp) && sp > worst_ispread)
      worst_ispread = sp, worst_ispread_where = targets[t].name;
  }
  say("\n");

  // ------------------------------------------------------------ paper protocol, unseen
  say("### Paper protocol on the gap-free targets other than the balance trial\n\n"
      "One marker (knee / shoulder / wrist, see the targets table) deleted from N %% of the "
      "trial on to its end (Federolf 2013's protocol; N %% kept); linear and spline cannot "
      "fill an end gap. Mean Euclidean error (mm) over the deleted frames, averaged over the "
      "trial × marker deletions that method filled (the target for auto: ≤ 8 / 8 / "
      "1.7 mm at 10 / 50 / 90 %% kept, and no worse than the better of pca and local).\n\n"
      "| method | 10 %% kept | 50 %% kept | 90 %% kept | deletions unfilled | deleted samples "
      "filled |\n|---|---|---|---|---|---|\n");
  std::vector<std::vector<double>> paper_mean(npm, std::vector<double>(3, kNaN));
  // auto against the better of pca and local, per deletion, on the deletions
  // auto and at least one of them fill.
  double vs_auto[3], vs_best[3];
  int vs_n[3];
  for (int k = 0; k < 3; ++k) {
    double sa = 0, sb = 0;
    int n = 0;
    for (const PaperRun& r : paper_runs) {
      if (r.keep_pct != kKeepPct[k]) continue;
      auto full = [&](int m) {
        const Evaluation& e = r.ev[m];
        return r.ok[m] && e.compared > 0 && e.unfilled == 0 ? e.mean_euclid : kNaN;
      };
      const double a = full(npm - 1), p = full(0), l = full(1);
      const double b = std::isfinite(p) && std::isfinite(l) ? std::min(p, l)
                       : std::isfinite(p)                   ? p
                                                            : l;
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      sa += a, sb += b, ++n;
    }
    vs_auto[k] = n ? sa / n : kNaN, vs_best[k] = n ? sb / n : kNaN, vs_n[k] = n;
  }
  double paper_cov = kNaN;
  for (int m = 0; m < npm; ++m) {
    int unfilled = 0, total = 0;
    long compared = 0, deleted = 0;
    say("| %s |", paper_m[m].name.c_str());
    for (int k = 0; k < 3; ++k) {
      double sum = 0;
      int n = 0;
      for (const PaperRun& r : paper_runs) {
        if (r.keep_pct != kKeepPct[k]) continue;
        ++total;
        const Evaluation& e = r.ev[m];
        compared += e.compared, deleted += e.compared + e.unfilled;
        if (!r.ok[m] || e.compared == 0 || e.unfilled > 0) {
          ++unfilled;
          continue;
        }
        sum += e.mean_euclid, ++n;
      }
      paper_mean[m][k] = n ? sum / n : kNaN;
      say(" %s |", fmt(paper_mean[m][k]).c_str());
    }
    say(" %d of %d | %s |\n", unfilled, total,
        fmt(deleted ? 100.0 * compared / deleted : kNaN, "%.1f%%").c_str());
    if (m == npm - 1) paper_cov = deleted ? 100.0 * compared / deleted : kNaN;
  }
  say("\nauto against the better of pca and local per deletion, on the deletions auto and "
      "at least one of them fill: ");
  for (int k = 0; k < 3; ++k)
    say("%s%d %% kept: auto %s, better of pca and local %s (%d deletions)", k ? "; " : "",
        kKeepPct[k], fmt(vs_auto[k]).c_str(), fmt(vs_best[k]).c_str(), vs_n[k]);
  say(".\n");
  say("\nPer deletion (auto: chosen method, expected mean → actual mean; others: actual mean, "
      "mm):\n\n| target | marker | kept | auto | pca (R2) | local | blend | rigid | pattern |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  for (const PaperRun& r : paper_runs) {
    const Target& tg = targets[r.target];
    const Evaluation& ea = r.ev[npm - 1];
    std::string a = "–";
    if (r.ok[npm - 1] && !ea.report.gaps.empty()) {
      const GapResult& g = ea.report.gaps.front();
      const MethodScore* sc = chosen_score(g);
      a = g.filled ? std::string(method_name(g.method)) + ", " +
                         (sc ? fmt(sc->mean_error * mm_per_unit(tg.trial.units), "%.1f")
                             : std::string("no estimate")) +
                         " → " + fmt(ea.mean_euclid, "%.2f")
                   : "unfilled";
    }
    say("| %s | %s (%s) | %d %% | %s |", tg.name.c_str(), tg.joint[r.joint].c_str(),
        kJoints[r.joint], r.keep_pct, a.c_str());
    for (int m = 0; m < npm - 1; ++m) {
      const Evaluation& e = r.ev[m];
      say(" %s |", r.ok[m] && e.compared > 0 && e.unfilled == 0 ? fmt(e.mean_euclid).c_str() : "–");
    }
    say("\n");
  }
  say("\n");

  // ------------------------------------------------------------ unfilled reasons, choices
  say("Why gaps stayed unfilled (all scenarios; gaps, not samples):\n\n"
      "| method | unfilled gaps | reasons |\n|---|---|---|\n");
  for (int m = 0; m < nm; ++m) {
    std::map<std::string, int> total;
    for (int s = 0; s < ns; ++s)
      for (const auto& [r, n] : why[s * nm + m]) total[r] += n;
    int sum = 0;
    std::vector<std::pair<int, std::string>> order;
    for (const auto& [r, n] : total) sum += n, order.push_back({-n, r});
    std::sort(order.begin(), order.end());
    std::string line;
    for (const auto& [n, r] : order)
      line += (line.empty() ? "" : "; ") + r + " (" + std::to_string(-n) + ")";
    say("| %s | %d | %s |\n", methods[m].name.c_str(), sum, line.c_str());
  }
  say("\n");
  std::vector<std::map<std::string, int>> picks(4);
  for (int s = 0; s < ns; ++s)
    for (const GapResult& g : auto_report[s].gaps)
      ++picks[bin_of(g.gap.length())][g.filled ? method_name(g.method) : "unfilled"];
  say("auto's choice per gap (all scenarios):\n\n| gap length | choices |\n|---|---|\n");
  for (int b = 0; b < 4; ++b) {
    std::string line;
    for (const auto& [name, n] : picks[b])
      line += (line.empty() ? "" : ", ") + name + " " + std::to_string(n);
    say("| %s | %s |\n", kBinNames[b], line.c_str());
  }
  say("\n");

  // ------------------------------------------------------------ summary, printed first
  std::string rest = g_out.substr(summary_at);
  g_out.resize(summary_at);
  const Calibration& pooled = cal[nt * 5 + 4];
  auto yes = [](bool ok) { return ok ? "yes" : "**no**"; };
  const double* pa = paper_mean[npm - 1].data();
  say("### Targets vs today\n\n"
      "The targets for this benchmark, and what today's auto reaches (details in the "
      "tables below). Ratio cells count only target × method (× bin) pairs with at least %ld "
      "samples both fill.\n\n| target | today | met |\n|---|---|---|\n",
      kMinRatioSamples);
  say("| auto / single method ≤ 1.00 per target, every single method | worst %s (%s); %d of %d "
      "target × method pairs above 1.00; without pca R1 (not an auto candidate) worst %s (%s) "
      "| %s |\n",
      fmt(worst_target_ratio).c_str(), worst_target_where.c_str(), target_pairs_over, target_pairs,
      fmt(worst_target_ratio_r2).c_str(), worst_target_where_r2.c_str(),
      yes(target_pairs_over == 0 && target_pairs > 0));
  say("| auto / single method ≤ 1.10 per gap-length bin | worst %s (%s); %d of %d target × "
      "method × bin cells above 1.10; without pca R1 worst %s (%s) | %s |\n",
      fmt(worst_bin_ratio).c_str(), worst_bin_where.c_str(), bin_pairs_over, bin_pairs,
      fmt(worst_bin_ratio_r2).c_str(), worst_bin_where_r2.c_str(),
      yes(bin_pairs_over == 0 && bin_pairs > 0));
  say("| auto fills ≥ 95 %% of the samples pca fills with an error under 10 mm | %s pooled; "
      "lowest %s (%s) | %s |\n",
      fmt(cov10_pooled, "%.1f%%").c_str(), fmt(worst_cov10, "%.1f%%").c_str(),
      worst_cov10_where.c_str(), yes(worst_cov10 >= 95));
  say("| auto fills ≥ 95 %% of all deleted samples, per protocol | transplant %s (%s of the "
      "samples some single method fills); paper protocol %s | %s |\n",
      fmt(cov_all_pooled, "%.1f%%").c_str(), fmt(cov_any_pooled, "%.1f%%").c_str(),
      fmt(paper_cov, "%.1f%%").c_str(), yes(cov_all_pooled >= 95 && paper_cov >= 95));
  say("| ≥ 80 %% of filled gaps within 0.5×–2× of expected | %s pooled (%d gaps with an "
      "estimate; %d without; %s within the band ± 0.1 mm); paper protocol %s | %s |\n",
      fmt(pooled.within_share(), "%.1f%%").c_str(), pooled.estimated, pooled.unestimated,
      fmt(pooled.within_slack_share(), "%.1f%%").c_str(),
      fmt(paper_cal.within_share(), "%.1f%%").c_str(),
      yes(pooled.within_share() >= 80 && paper_cal.within_share() >= 80));
  say("| ≤ 1 %% of filled samples in gaps > 3× expected + 2 mm | %s pooled; paper protocol "
      "%s | %s |\n",
      fmt(pooled.bad_share(), "%.2f%%").c_str(), fmt(paper_cal.bad_share(), "%.2f%%").c_str(),
      yes(pooled.bad_share() <= 1 && paper_cal.bad_share() <= 1));
  say("| one candidate set: every method that fills a gap alone has an estimate in auto's "
      "report | %ld of %ld (gap, method) pairs without one (pca %ld, local %ld, blend %ld); "
      "paper protocol %ld of %ld | %s |\n",
      total_no_estimate, total_fills_alone, pca_no_estimate, local_no_estimate, blend_no_estimate,
      paper_no_estimate, paper_fills_alone, yes(total_no_estimate == 0 && paper_no_estimate == 0));
  say("| no filled gap with an actual mean error above 50 mm | %d of %d filled gaps | %s |\n",
      auto_over50, auto_filled_gaps, yes(auto_over50 == 0));
  say("| paper protocol, auto ≤ 8 / 8 / 1.7 mm at 10 / 50 / 90 %% kept | %s / %s / %s | %s "
      "|\n",
      fmt(pa[0]).c_str(), fmt(pa[1]).c_str(), fmt(pa[2]).c_str(),
      yes(pa[0] <= 8 && pa[1] <= 8 && pa[2] <= 1.7));
  bool vs_ok = true;
  for (int k = 0; k < 3; ++k) vs_ok = vs_ok && !(vs_auto[k] > vs_best[k]);
  say("| paper protocol, auto ≤ the better of pca and local (per deletion, where one of them "
      "fills) | auto %s / %s / %s against %s / %s / %s | %s |\n",
      fmt(vs_auto[0]).c_str(), fmt(vs_auto[1]).c_str(), fmt(vs_auto[2]).c_str(),
      fmt(vs_best[0]).c_str(), fmt(vs_best[1]).c_str(), fmt(vs_best[2]).c_str(), yes(vs_ok));
  if (stability)
    say("| auto's mean per target varies ≤ 10 %% over seeds 1–5 | validation seeds: worst %s "
        "(%s); imposition seeds: worst %s (%s) | %s |\n",
        fmt(worst_vspread, "%.0f%%").c_str(), worst_vspread_where.c_str(),
        fmt(worst_ispread, "%.0f%%").c_str(), worst_ispread_where.c_str(),
        yes(worst_vspread <= 10));
  say("\n");
  g_out += rest;
  std::fwrite(g_out.data(), 1, g_out.size(), stdout);
  g_out.clear();
}

// ---------------------------------------------------------------- section 4
//
// Training on other trials (issue 15): each trial is cut in two halves, and
// each half is the target with the other as its training trial (both ways).
// A knee, a shoulder, a wrist and a heel marker are deleted from 10 % and
// from 50 % of the target on, one at a time; auto (the default) fills it
// without and with the other half (fill_trained). Scored: the mean error
// (mm) over the deleted samples each fills, on the samples both fill, and
// the share of the deleted samples each fills (auto may leave a gap), and the
// time per fill.
//   GAPLESS_BENCH_ONLY=4             section 4 only

struct TrainSpec {
  const char* file;
  const char* markers[4];  // knee, shoulder, wrist, heel
};

const TrainSpec kTrainSpecs[] = {
    {kBalance, {"RKNE", "RSHO", "RWRA", "RHEE"}},
    {"opensim-core/constraintTest.trc", {"R.Knee", "R.Shoulder", "R.Wrist", "R.Heel"}},
    {"btk/SprintMotion.trc", {"R.Knee.Lat", "R.AC", "R.Wrist.Rad", "R.Calca"}},
};

struct TrainCase {
  int spec = 0, half = 0, marker = 0, cut = 0;  // cut: 0 = from 10 %, 1 = from 50 %
};

struct TrainResult {
  double sum_alone = 0, sum_trained = 0;  // error sums over the samples both fill
  int both = 0, removed = 0, filled_alone = 0, filled_trained = 0;
  double mean_alone = kNaN, mean_trained = kNaN;  // over each one's own fills
  double ms_alone = 0, ms_trained = 0;
  // Gaps auto held back (over the limit): the held fill's actual and
  // expected mean error (mm), alone [0] and trained [1].
  int held[2] = {};
  double held_actual[2] = {}, held_expected[2] = {};
};

void training_section() {
  std::printf("## 4. Training on other trials (`--train`)\n\n");
  std::vector<Trial> halves[3];
  int found[3] = {};
  for (int s = 0; s < 3; ++s) {
    Result<Trial> t = load(kTrainSpecs[s].file);
    if (!t) {
      std::printf("(%s skipped: %s)\n\n", kTrainSpecs[s].file, t.error().c_str());
      continue;
    }
    const int n = static_cast<int>(t->num_frames()), h = n / 2;
    halves[s] = {coordinates(*t, 0, h), coordinates(*t, h, n - h)};
    for (const char* m : kTrainSpecs[s].markers) found[s] += marker_index(*t, m) >= 0;
  }
  std::vector<TrainCase> cases;
  for (int s = 0; s < 3; ++s)
    for (int h = 0; h < 2 && halves[s].size() == 2; ++h)
      for (int m = 0; m < 4; ++m)
        for (int c = 0; c < 2; ++c)
          if (marker_index(halves[s][h], kTrainSpecs[s].markers[m]) >= 0)
            cases.push_back({s, h, m, c});
  std::vector<TrainResult> results(cases.size());
  using Clock = std::chrono::steady_clock;
  parallel_for(static_cast<int>(cases.size()), [&](int i) {
    const TrainCase& c = cases[i];
    const Trial& truth = halves[c.spec][c.half];
    const Trial& other = halves[c.spec][1 - c.half];
    const int m = marker_index(truth, kTrainSpecs[c.spec].markers[c.marker]);
    const int frames = static_cast<int>(truth.num_frames());
    const int start = c.cut == 0 ? frames / 10 : frames / 2;
    Trial gapped = truth;
    std::vector<int> removed;  // frames whose sample was measured and is deleted
    for (int f = start; f < frames; ++f) {
      if (!truth.missing(f, m)) removed.push_back(f);
      for (int a = 0; a < 3; ++a) gapped.at(f, m, a) = kNaN;
    }
    Trial alone = gapped, trained = gapped;
    const auto t0 = Clock::now();
    Result<FillReport> rep_alone = fill(alone, FillOptions{});
    const auto t1 = Clock::now();
    Result<FillReport> rep_trained = fill_trained(trained, {{"other half", &other}}, FillOptions{});
    const auto t2 = Clock::now();
    const bool ok_alone = rep_alone.ok(), ok_trained = rep_trained.ok();
    TrainResult& r = results[i];
    const double unit_mm = mm_per_unit(truth.units);
    for (int k = 0; k < 2; ++k) {
      const Result<FillReport>& rep = k == 0 ? rep_alone : rep_trained;
      if (!rep.ok()) continue;
      for (const GapResult& g : rep->gaps) {
        if (!g.over_limit || g.held.empty()) continue;
        double sum = 0;
        int n = 0;
        for (int f = g.gap.start; f <= g.gap.end; ++f) {
          if (truth.missing(f, m)) continue;
          double e2 = 0;
          for (int a = 0; a < 3; ++a)
            e2 += std::pow(g.held[(f - g.gap.start) * 3 + a] - truth.at(f, m, a), 2);
          sum += std::sqrt(e2) * unit_mm, ++n;
        }
        if (!n) continue;
        ++r.held[k];
        r.held_actual[k] += sum / n;
        r.held_expected[k] += g.expected_mean * unit_mm;
      }
    }
    r.ms_alone = std::chrono::duration<double, std::milli>(t1 - t0).count();
    r.ms_trained = std::chrono::duration<double, std::milli>(t2 - t1).count();
    r.removed = static_cast<int>(removed.size());
    const double mm = mm_per_unit(truth.units);
    auto error = [&](const Trial& t, int f) {
      double e2 = 0;
      for (int a = 0; a < 3; ++a) e2 += std::pow(t.at(f, m, a) - truth.at(f, m, a), 2);
      return std::sqrt(e2) * mm;
    };
    double own_alone = 0, own_trained = 0;
    for (int f : removed) {
      const bool a = ok_alone && !alone.missing(f, m), t = ok_trained && !trained.missing(f, m);
      if (a) ++r.filled_alone, own_alone += error(alone, f);
      if (t) ++r.filled_trained, own_trained += error(trained, f);
      if (a && t) ++r.both, r.sum_alone += error(alone, f), r.sum_trained += error(trained, f);
    }
    if (r.filled_alone) r.mean_alone = own_alone / r.filled_alone;
    if (r.filled_trained) r.mean_trained = own_trained / r.filled_trained;
  });

  std::printf(
      "Each trial cut in two halves; each half is the target and the other half its training "
      "trial (both ways). One marker deleted from 10 %% or from 50 %% of the target on; auto "
      "(the default options) fills it without and with `--train` (the other half). Error: mean "
      "Euclidean error (mm) over the deleted samples each one fills; *both*: over the samples "
      "both fill. Filled: share of the deleted samples filled (auto leaves a gap it expects "
      "worse than 25 mm). Time: mean wall time per fill (2 fills at a time on 2 cores).\n\n");
  std::printf("| trial | deleted from | marker | error alone | error trained | both: alone | "
              "both: trained | filled alone | filled trained |\n|---|---|---|---|---|---|---|---|---|\n");
  double grand[2][2] = {}, both[2][2] = {};  // [cut][alone/trained]
  int removed_total[2] = {}, filled_total[2][2] = {}, n_both[2] = {};
  double ms[2] = {};
  for (int s = 0; s < 3; ++s)
    for (int c = 0; c < 2; ++c)
      for (int mk = 0; mk < 4; ++mk) {
        TrainResult sum;
        double own[2] = {}, ownn[2] = {};
        for (size_t i = 0; i < cases.size(); ++i) {
          const TrainCase& k = cases[i];
          if (k.spec != s || k.cut != c || k.marker != mk) continue;
          const TrainResult& r = results[i];
          sum.sum_alone += r.sum_alone, sum.sum_trained += r.sum_trained, sum.both += r.both;
          sum.removed += r.removed, sum.filled_alone += r.filled_alone;
          sum.filled_trained += r.filled_trained;
          if (r.filled_alone) own[0] += r.mean_alone * r.filled_alone, ownn[0] += r.filled_alone;
          if (r.filled_trained)
            own[1] += r.mean_trained * r.filled_trained, ownn[1] += r.filled_trained;
          ms[0] += r.ms_alone, ms[1] += r.ms_trained;
        }
        if (sum.removed == 0) continue;
        grand[c][0] += own[0], grand[c][1] += own[1];
        filled_total[c][0] += sum.filled_alone, filled_total[c][1] += sum.filled_trained;
        both[c][0] += sum.sum_alone, both[c][1] += sum.sum_trained, n_both[c] += sum.both;
        removed_total[c] += sum.removed;
        std::printf("| %s | %d %% | %s | %s | %s | %s | %s | %.0f %% | %.0f %% |\n",
                    kTrainSpecs[s].file, c == 0 ? 10 : 50, kTrainSpecs[s].markers[mk],
                    fmt(ownn[0] ? own[0] / ownn[0] : kNaN).c_str(),
                    fmt(ownn[1] ? own[1] / ownn[1] : kNaN).c_str(),
                    fmt(sum.both ? sum.sum_alone / sum.both : kNaN).c_str(),
                    fmt(sum.both ? sum.sum_trained / sum.both : kNaN).c_str(),
                    100.0 * sum.filled_alone / sum.removed, 100.0 * sum.filled_trained / sum.removed);
      }
  std::printf("\n| deleted from | error alone | error trained | both: alone | both: trained | "
              "ratio (both) | filled alone | filled trained |\n|---|---|---|---|---|---|---|---|\n");
  for (int c = 0; c < 2; ++c) {
    if (!removed_total[c]) continue;
    const double ba = n_both[c] ? both[c][0] / n_both[c] : kNaN;
    const double bt = n_both[c] ? both[c][1] / n_both[c] : kNaN;
    std::printf("| %d %% | %s | %s | %s | %s | %s | %.1f %% | %.1f %% |\n", c == 0 ? 10 : 50,
                fmt(filled_total[c][0] ? grand[c][0] / filled_total[c][0] : kNaN).c_str(),
                fmt(filled_total[c][1] ? grand[c][1] / filled_total[c][1] : kNaN).c_str(),
                fmt(ba).c_str(), fmt(bt).c_str(), fmt(bt / ba, "%.2f").c_str(),
                100.0 * filled_total[c][0] / removed_total[c],
                100.0 * filled_total[c][1] / removed_total[c]);
  }
  int held[2] = {};
  double held_actual[2] = {}, held_expected[2] = {};
  for (const TrainResult& r : results)
    for (int k = 0; k < 2; ++k)
      held[k] += r.held[k], held_actual[k] += r.held_actual[k],
          held_expected[k] += r.held_expected[k];
  for (int k = 0; k < 2; ++k)
    if (held[k])
      std::printf("\n%s, auto held %d gap%s over the limit: the held fill's actual mean error "
                  "%.1f mm, its expectation %.1f mm (means over those gaps).\n",
                  k == 0 ? "Alone" : "Trained", held[k], held[k] == 1 ? "" : "s",
                  held_actual[k] / held[k], held_expected[k] / held[k]);
  const int n = static_cast<int>(cases.size());
  std::printf("\nTime: %.0f ms per fill alone, %.0f ms trained (%.2fx), mean over %d fills "
              "each.\n\n",
              n ? ms[0] / n : kNaN, n ? ms[1] / n : kNaN, ms[0] > 0 ? ms[1] / ms[0] : kNaN, n);
  std::fflush(stdout);
}


// ---------------------------------------------------------------- section 5
//
// Short crops (120, 200 and 300 frames) of the gap-free trials, one marker
// (knee, shoulder, wrist, heel, toe) missing for 30, 50 or 70 % of the crop
// at its start, inside it or at its end: short trials and markers missing
// for most of one, where a crop may open still and then move (a sprint
// start), so that the simulated gaps lie where nothing moves. Not tuned on:
// added to check a rule found on them (docs/accuracy.md, section 5).
// GAPLESS_BENCH_ONLY=5 runs it alone; GAPLESS_BENCH_SEEDS as section 3.

const char* const kCropTargets[] = {kBalance, "opensim-core/constraintTest.trc",
                                    "btk/SprintMotion.trc", "btk/Dance.c3d"};
const std::vector<std::string> kCropMarkers[] = {
    {"LKNE", "L.Knee.Lat", "L.Knee", "Channel122"},
    {"LSHO", "L.AC", "L.Shoulder", "Channel117"},
    {"LWRA", "L.Wrist.Rad", "L.Wrist", "Channel125"},
    {"LHEE", "L.Heel", "L.Calca"},
    {"LTOE", "L.Toe", "L.Foot.Med"}};
const char* const kCropKinds[] = {"start", "interior", "end"};
const Method kCropSingles[] = {Method::Pca, Method::Local, Method::Blend};

struct CropCase {
  int target = 0, from = 0, frames = 0, marker = 0, kind = 0, start = 0, length = 0;
  unsigned seed = 0;
};
struct CropResult {
  bool filled = false;
  double expected = kNaN, actual = kNaN;  // auto's, mm
  Method method = Method::Auto;
  std::vector<double> auto_err, single_err[3];  // per removed sample, mm
};

// The gap-free trials `names` (coordinates only; an empty trial for one
// that cannot be read), for sections 5-7.
template <size_t N>
std::vector<Trial> gap_free_trials(const char* const (&names)[N]) {
  std::vector<Trial> trials;
  for (const char* f : names) {
    Result<Trial> t = load(f);
    trials.push_back(t ? coordinates(*t, 0, static_cast<int>(t->num_frames())) : Trial{});
  }
  return trials;
}

void short_crops_section() {
  std::printf("## 5. Short crops, one marker missing for most of them\n\n");
  const std::vector<Trial> trials = gap_free_trials(kCropTargets);
  const unsigned seeds = static_cast<unsigned>(std::max(1, env_int("GAPLESS_BENCH_SEEDS", 5)));
  std::vector<CropCase> cases;
  for (unsigned seed = 1; seed <= seeds; ++seed)
    for (int t = 0; t < 4; ++t) {
      const int n = static_cast<int>(trials[t].num_frames());
      std::mt19937 rng(seed * 7919u + static_cast<unsigned>(t) * 104729u);
      for (int frames : {120, 200, 300}) {
        if (n < frames + 1) continue;
        for (int crop = 0; crop < 2; ++crop) {
          const int from = static_cast<int>(rng() % static_cast<unsigned>(n - frames));
          for (int m = 0; m < 5; ++m) {
            int marker = -1;
            for (const std::string& name : kCropMarkers[m])
              if (marker < 0) marker = marker_index(trials[t], name);
            for (int kind = 0; kind < 3; ++kind) {
              const int share = 30 + 20 * static_cast<int>(rng() % 3u);  // drawn even when unused
              const int length = frames * share / 100;
              const int room = frames - length - 10;
              const int inside = 5 + static_cast<int>(rng() % static_cast<unsigned>(room));
              if (marker < 0) continue;
              const int start = kind == 0 ? 0 : kind == 2 ? frames - length : inside;
              cases.push_back({t, from, frames, marker, kind, start, length, seed});
            }
          }
        }
      }
    }
  std::vector<CropResult> results(cases.size());
  parallel_for(static_cast<int>(cases.size()), [&](int i) {
    const CropCase& c = cases[i];
    const Trial truth = coordinates(trials[c.target], c.from, c.frames);
    Removed removed;
    const Trial gapped = punch(truth, c.marker, c.start, c.length, &removed);
    CropResult& r = results[i];
    FillOptions o;  // auto, the defaults
    FillReport report;
    r.auto_err = errors_after_fill(truth, gapped, removed, o, &report);
    if (!report.gaps.empty() && report.gaps[0].filled) {
      r.filled = true;
      r.method = report.gaps[0].method;
      r.expected = report.gaps[0].expected_mean * mm_per_unit(truth.units);
      r.actual = mean_of(r.auto_err);
    }
    for (int k = 0; k < 3; ++k)
      r.single_err[k] = errors_after_fill(truth, gapped, removed, options_for(kCropSingles[k]));
  });

  std::printf(
      "Crops of 120, 200 and 300 frames of the four gap-free trials, two per length and seed at "
      "random offsets; in each, the left knee, shoulder, wrist, heel or toe marker (where the "
      "trial has it; btk/Dance.c3d: its three markers of section 3) deleted for 30, 50 or 70 %% "
      "of the crop (drawn) at its start, inside it or at its end; %u seeds, %zu gaps. auto with "
      "its defaults; pca, local and blend alone. auto / single: ratio of the mean errors on the "
      "samples both fill. Calibration as in section 3.\n\n",
      seeds, cases.size());
  std::printf(
      "| deleted at | gaps | auto fills | auto mean mm | auto / pca | auto / local | auto / blend "
      "| filled gaps within 0.5–2× | filled samples in gaps > 3× + 2 mm | filled gaps > 50 mm |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (int kind = -1; kind < 3; ++kind) {
    int gaps = 0, filled = 0, band = 0, over50 = 0;
    long samples = 0, bad = 0;
    double ratio_num[3] = {}, ratio_den[3] = {}, sum = 0;
    long count = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
      if (kind >= 0 && cases[i].kind != kind) continue;
      const CropResult& r = results[i];
      ++gaps;
      for (size_t k = 0; k < r.auto_err.size(); ++k) {
        if (!std::isfinite(r.auto_err[k])) continue;
        sum += r.auto_err[k], ++count;
        for (int j = 0; j < 3; ++j)
          if (std::isfinite(r.single_err[j][k]))
            ratio_num[j] += r.auto_err[k], ratio_den[j] += r.single_err[j][k];
      }
      if (!r.filled) continue;
      ++filled;
      samples += cases[i].length;
      band += r.actual >= 0.5 * r.expected && r.actual <= 2 * r.expected;
      bad += r.actual > 3 * r.expected + 2 ? cases[i].length : 0;
      over50 += r.actual > 50;
    }
    auto share = [](double a, double b) { return b > 0 ? fmt(100.0 * a / b, "%.1f%%") : "–"; };
    std::printf("| %s | %d | %s | %s | %s | %s | %s | %s | %s | %d |\n",
                kind < 0 ? "**all**" : kCropKinds[kind], gaps, share(filled, gaps).c_str(),
                fmt(count ? sum / count : kNaN).c_str(),
                fmt(ratio_den[0] > 0 ? ratio_num[0] / ratio_den[0] : kNaN).c_str(),
                fmt(ratio_den[1] > 0 ? ratio_num[1] / ratio_den[1] : kNaN).c_str(),
                fmt(ratio_den[2] > 0 ? ratio_num[2] / ratio_den[2] : kNaN).c_str(),
                share(band, filled).c_str(), share(bad, samples).c_str(), over50);
  }
  // The filled gaps furthest from their expectation.
  std::vector<size_t> worst;
  for (size_t i = 0; i < cases.size(); ++i)
    if (results[i].filled && results[i].actual > 3 * results[i].expected + 2) worst.push_back(i);
  std::sort(worst.begin(), worst.end(),
            [&](size_t a, size_t b) { return results[a].actual > results[b].actual; });
  std::printf("\nFilled gaps more than 3× + 2 mm off (%zu):\n\n", worst.size());
  for (size_t w = 0; w < worst.size() && w < 10; ++w) {
    const CropCase& c = cases[worst[w]];
    const CropResult& r = results[worst[w]];
    std::printf("- %s [%d–%d], %s, frames %d–%d of the crop (%s, seed %u): %s, expected %s mm, "
                "actual %s mm\n",
                kCropTargets[c.target], c.from, c.from + c.frames - 1,
                trials[c.target].markers[c.marker].c_str(), c.start, c.start + c.length - 1,
                kCropKinds[c.kind], c.seed, method_name(r.method), fmt(r.expected, "%.1f").c_str(),
                fmt(r.actual, "%.1f").c_str());
  }
  std::printf("\n");
  std::fflush(stdout);
}
// ---------------------------------------------------------------- section 6
//
// Faults that leave a marker where it cannot be on its segment, put into the
// gap-free trials around one gap of one marker: stuck back 30 or 50 mm
// elsewhere (from the middle of the gap on: the truth for the gap's first
// half is where it was, for its second half where it went), a ghost sample
// 60 mm off in the middle of the gap (splitting it in two), a value the
// exporter froze for 0.2 s before the gap, and no fault (the controls: a
// flag there is a false one). auto with its defaults. Not tuned on: added
// to check the relocation check (fill_checks.h) away from the probes it was
// found by. GAPLESS_BENCH_ONLY=6 runs it alone; GAPLESS_BENCH_SEEDS sets the
// seeds (default 2: 6 markers x 3 lengths x 5 faults per trial and seed).

const char* const kFaultTargets[] = {kBalance, "opensim-core/constraintTest.trc",
                                     "btk/SprintMotion.trc", "btk/Dance.c3d"};
const char* const kFaults[] = {"none", "stuck back 30 mm", "stuck back 50 mm", "ghost 60 mm",
                               "frozen 0.2 s"};

struct FaultCase {
  int target = 0, marker = 0, start = 0, length = 0, fault = 0;
  unsigned seed = 0;
};
struct FaultResult {
  bool flagged = false, held = false, filled = false;
  double expected = kNaN, actual = kNaN;  // mm; of the gap (or gaps) auto filled, sample-weighted
  bool warned = false;                     // a filled gap carries some warning
};

void faults_section() {
  std::printf("## 6. Markers that cannot be where they are on their segment\n\n");
  const std::vector<Trial> trials = gap_free_trials(kFaultTargets);
  const unsigned seeds = static_cast<unsigned>(std::max(1, env_int("GAPLESS_BENCH_SEEDS", 2)));
  std::vector<FaultCase> cases;
  for (unsigned seed = 1; seed <= seeds; ++seed)
    for (int t = 0; t < 4; ++t) {
      const int n = static_cast<int>(trials[t].num_frames());
      const int markers = static_cast<int>(trials[t].num_markers());
      if (n < 400 || markers < 4) continue;
      std::mt19937 rng(seed * 6151u + static_cast<unsigned>(t) * 3571u);
      for (int k = 0; k < 6; ++k) {
        const int marker = static_cast<int>(rng() % static_cast<unsigned>(markers));
        for (int length : {10, 60, 200}) {
          const int start = n / 5 + static_cast<int>(rng() % static_cast<unsigned>(n - 2 * (n / 5) - length));
          for (int fault = 0; fault < 5; ++fault) cases.push_back({t, marker, start, length, fault, seed});
        }
      }
    }
  std::vector<FaultResult> results(cases.size());
  parallel_for(static_cast<int>(cases.size()), [&](int i) {
    const FaultCase& c = cases[i];
    const Trial& original = trials[c.target];
    const int n = static_cast<int>(original.num_frames());
    const int m = c.marker;
    const double per_mm = 1.0 / mm_per_unit(original.units);
    Trial truth = original, gapped = original;
    std::mt19937 rng(c.seed * 977u + static_cast<unsigned>(i));
    std::normal_distribution<double> normal(0, 1);
    double dir[3];
    double norm = 0;
    for (double& d : dir) d = normal(rng), norm += d * d;
    for (double& d : dir) d /= std::sqrt(norm);
    const int end = c.start + c.length - 1;
    if (c.fault == 1 || c.fault == 2) {
      // In the frame of the three markers nearest to it on average: a move
      // on its segment, carried along as the segment turns.
      std::vector<std::pair<double, int>> near;
      for (int d = 0; d < static_cast<int>(original.num_markers()); ++d) {
        if (d == m) continue;
        double sum = 0;
        int k = 0;
        for (int f = 0; f < n; f += 10) {
          if (original.missing(f, m) || original.missing(f, d)) continue;
          double e2 = 0;
          for (int a = 0; a < 3; ++a) e2 += std::pow(original.at(f, m, a) - original.at(f, d, a), 2);
          sum += std::sqrt(e2), ++k;
        }
        if (k > 0) near.push_back({sum / k, d});
      }
      std::sort(near.begin(), near.end());
      const double by = (c.fault == 1 ? 30.0 : 50.0) * per_mm;
      for (int f = (c.start + end) / 2; f < n && near.size() >= 3; ++f) {
        double u[3], v[3], w[3];
        for (int a = 0; a < 3; ++a) {
          u[a] = original.at(f, near[1].second, a) - original.at(f, near[0].second, a);
          v[a] = original.at(f, near[2].second, a) - original.at(f, near[0].second, a);
        }
        const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        for (double& x : u) x /= nu;
        const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        for (int a = 0; a < 3; ++a) v[a] -= uv * u[a];
        const double nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (double& x : v) x /= nv;
        w[0] = u[1] * v[2] - u[2] * v[1], w[1] = u[2] * v[0] - u[0] * v[2],
        w[2] = u[0] * v[1] - u[1] * v[0];
        for (int a = 0; a < 3; ++a) {
          const double d = by * (dir[0] * u[a] + dir[1] * v[a] + dir[2] * w[a]);
          if (std::isfinite(d)) truth.at(f, m, a) += d, gapped.at(f, m, a) += d;
        }
      }
    }
    if (c.fault == 4) {
      const int frozen = std::max(2, static_cast<int>(std::lround(0.2 * original.rate)));
      for (int f = std::max(1, c.start - frozen); f < c.start; ++f)
        for (int a = 0; a < 3; ++a) gapped.at(f, m, a) = gapped.at(std::max(0, c.start - frozen - 1), m, a);
    }
    for (int f = c.start; f <= end; ++f)
      for (int a = 0; a < 3; ++a) gapped.at(f, m, a) = kNaN;
    const int ghost = (c.start + end) / 2;
    if (c.fault == 3)
      for (int a = 0; a < 3; ++a) gapped.at(ghost, m, a) = original.at(ghost, m, a) + 60.0 * per_mm * dir[a];
    Trial work = gapped;
    FillOptions o;  // auto, the defaults
    Result<FillReport> r = fill(work, o);
    FaultResult& out = results[i];
    if (!r) return;
    const double mm = mm_per_unit(original.units);
    double err = 0, expected = 0;
    int samples = 0;
    for (const GapResult& g : r->gaps) {
      if (g.gap.marker != m || g.gap.end < c.start || g.gap.start > end) continue;
      for (const std::string& w : g.warnings)
        out.flagged = out.flagged || w.find("across the gap") != std::string::npos ||
                      w.find("between two of its gaps") != std::string::npos ||
                      w.find("holds one exact position") != std::string::npos;
      if (!g.filled) {
        out.held = true;
        continue;
      }
      out.warned = out.warned || !g.warnings.empty();
      for (int f = g.gap.start; f <= g.gap.end; ++f) {
        double e2 = 0;
        for (int a = 0; a < 3; ++a) e2 += std::pow(work.at(f, m, a) - truth.at(f, m, a), 2);
        err += std::sqrt(e2) * mm, expected += g.expected_mean * mm, ++samples;
      }
    }
    if (samples > 0) {
      out.filled = true;
      out.actual = err / samples;
      out.expected = expected / samples;
    }
  });
  std::printf(
      "Faults put into the four gap-free trials around one gap (10, 60 or 200 frames, inside the "
      "trial's middle three fifths) of 6 random markers per trial and seed: the marker stuck back "
      "30 or 50 mm elsewhere on its segment from the middle of the gap on (in the frame of its "
      "three nearest markers, a random direction; the truth for the gap's second half is the new "
      "place), a ghost sample 60 mm off in the middle of the gap, its value frozen for 0.2 s "
      "before the gap, or nothing (the controls); %u seeds, %zu cases. auto with its defaults. "
      "\"Flagged\": a gap of the case carries the relocation warning (fill_checks.h; on a control "
      "it is a false flag). \"Filled good-looking, off\": auto filled it, with no warning at all, "
      "and its mean error is more than 3× expected + 2 mm (the silent wrong fill the check is "
      "for).\n\n",
      seeds, cases.size());
  std::printf("| fault | cases | flagged | auto held (some of it) | auto filled, no warning | "
              "filled good-looking, off | mean error of the fills without a warning (mm) |\n"
              "|---|---|---|---|---|---|---|\n");
  for (int fault = 0; fault < 5; ++fault) {
    int count = 0, flagged = 0, held = 0, quiet = 0, off = 0;
    double sum = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
      if (cases[i].fault != fault) continue;
      const FaultResult& r = results[i];
      ++count, flagged += r.flagged, held += r.held;
      if (r.filled && !r.warned) {
        ++quiet, sum += r.actual;
        off += r.actual > 3 * r.expected + 2;
      }
    }
    std::printf("| %s | %d | %d | %d | %d | %d | %s |\n", kFaults[fault], count, flagged, held,
                quiet, off, fmt(quiet ? sum / quiet : kNaN).c_str());
  }
  std::printf("\nPer trial, flagged of the cases with a fault / false flags of the controls:\n\n"
              "| trial | flagged (faults) | false flags (controls) |\n|---|---|---|\n");
  for (int t = 0; t < 4; ++t) {
    int faults = 0, hit = 0, controls = 0, false_flags = 0;
    for (size_t i = 0; i < cases.size(); ++i) {
      if (cases[i].target != t) continue;
      if (cases[i].fault == 0)
        ++controls, false_flags += results[i].flagged;
      else
        ++faults, hit += results[i].flagged;
    }
    std::printf("| %s | %d of %d | %d of %d |\n", kFaultTargets[t], hit, faults, false_flags,
                controls);
  }
  std::printf("\n");
  std::fflush(stdout);
}
// ---------------------------------------------------------------- section 7
//
// The gap-free trials at lower sample rates (every 2nd, 4th and 8th frame
// kept), with gaps of 0.2 s in 4 random markers each (one per marker, in the
// trial's middle three fifths, overlapping or not as drawn): auto and the
// model methods alone, on the samples all of them fill. Added to measure
// what a probe found (border blending's step out of a gap errs as dt^3), not
// tuned on. GAPLESS_BENCH_ONLY=7 runs it alone; GAPLESS_BENCH_SEEDS sets the
// seeds (default 10).

const Method kRateMethods[] = {Method::Pca, Method::Local, Method::Blend, Method::Auto};

void rates_section() {
  std::printf("## 7. Lower sample rates\n\n");
  const std::vector<Trial> trials = gap_free_trials(kFaultTargets);
  const unsigned seeds = static_cast<unsigned>(std::max(1, env_int("GAPLESS_BENCH_SEEDS", 10)));
  struct RateCase {
    int target = 0, step = 1;
    unsigned seed = 0;
  };
  std::vector<RateCase> cases;
  for (int t = 0; t < 4; ++t)
    for (int step : {1, 2, 4, 8})
      for (unsigned seed = 1; seed <= seeds; ++seed)
        if (static_cast<int>(trials[t].num_frames()) / step >= 100) cases.push_back({t, step, seed});
  constexpr int kMethods = 4;
  struct RateResult {
    std::vector<double> err[kMethods];  // per removed sample, mm
    int filled = 0, band = 0, gaps = 0;  // auto's filled gaps, within 0.5-2x, all gaps
  };
  std::vector<RateResult> results(cases.size());
  parallel_for(static_cast<int>(cases.size()), [&](int i) {
    const RateCase& c = cases[i];
    const Trial& full = trials[c.target];
    const int n = static_cast<int>(full.num_frames()) / c.step;
    Trial truth;
    truth.markers = full.markers;
    truth.units = full.units;
    truth.rate = full.rate / c.step;
    const size_t w = full.num_markers() * 3;
    for (int f = 0; f < n; ++f)
      truth.xyz.insert(truth.xyz.end(), full.xyz.begin() + static_cast<std::ptrdiff_t>(f * c.step * w),
                       full.xyz.begin() + static_cast<std::ptrdiff_t>((f * c.step + 1) * w));
    std::mt19937 rng(c.seed * 4099u + static_cast<unsigned>(c.target) * 131u + static_cast<unsigned>(c.step));
    const int length = std::max(3, static_cast<int>(std::lround(0.2 * truth.rate)));
    Removed removed;
    Trial gapped = truth;
    std::vector<Gap> gaps;
    for (int k = 0; k < 4; ++k) {
      const int m = static_cast<int>(rng() % static_cast<unsigned>(truth.num_markers()));
      bool used = false;
      for (const Gap& g : gaps) used = used || g.marker == m;
      const int start = n / 5 + static_cast<int>(rng() % static_cast<unsigned>(std::max(1, n - 2 * (n / 5) - length)));
      if (used) continue;
      gapped = punch(gapped, m, start, length, &removed);
      gaps.push_back(Gap{m, start, start + length - 1, false, false});
    }
    RateResult& r = results[i];
    for (int k = 0; k < kMethods; ++k) {
      FillOptions o = kRateMethods[k] == Method::Auto ? FillOptions{} : options_for(kRateMethods[k]);
      FillReport report;
      r.err[k] = errors_after_fill(truth, gapped, removed, o, &report);
      if (kRateMethods[k] != Method::Auto) continue;
      for (const GapResult& g : report.gaps) {
        ++r.gaps;
        if (!g.filled) continue;
        double sum = 0;
        int count = 0;
        for (size_t q = 0; q < removed.samples.size(); ++q)
          if (removed.samples[q].second == g.gap.marker && removed.samples[q].first >= g.gap.start &&
              removed.samples[q].first <= g.gap.end && std::isfinite(r.err[k][q]))
            sum += r.err[k][q], ++count;
        if (count == 0) continue;
        ++r.filled;
        const double actual = sum / count, expected = g.expected_mean * mm_per_unit(truth.units);
        r.band += actual >= 0.5 * expected && actual <= 2 * expected;
      }
    }
  });
  std::printf(
      "The four gap-free trials with every 2nd, 4th and 8th frame kept (and as recorded), gaps "
      "of 0.2 s (at least 3 frames) in 4 random markers each, in the trial's middle three "
      "fifths; %u seeds per trial and rate. Mean Euclidean error (mm) on the samples every "
      "method of the row fills; auto with its defaults, the others alone (no validation). "
      "\"auto's filled gaps within 0.5–2×\": its actual mean within 0.5–2× its expected one.\n\n",
      seeds);
  std::printf("| trial | rate Hz | gaps | auto fills | pca (R2) | local | blend | auto | auto / best "
              "of the three | auto's filled gaps within 0.5–2× |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  for (int t = 0; t < 4; ++t)
    for (int step : {1, 2, 4, 8}) {
      double sum[kMethods] = {};
      long count = 0, filled_samples = 0, removed_samples = 0;
      int gaps = 0, filled = 0, band = 0;
      bool any = false;
      for (size_t i = 0; i < cases.size(); ++i) {
        if (cases[i].target != t || cases[i].step != step) continue;
        any = true;
        const RateResult& r = results[i];
        gaps += r.gaps, filled += r.filled, band += r.band;
        for (size_t q = 0; q < r.err[0].size(); ++q) {
          ++removed_samples;
          filled_samples += std::isfinite(r.err[3][q]);
          bool all = true;
          for (int k = 0; k < kMethods; ++k) all = all && std::isfinite(r.err[k][q]);
          if (!all) continue;
          for (int k = 0; k < kMethods; ++k) sum[k] += r.err[k][q];
          ++count;
        }
      }
      if (!any) continue;
      const double best = std::min({sum[0], sum[1], sum[2]});
      auto mean = [&](int k) { return fmt(count ? sum[k] / count : kNaN); };
      std::printf("| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s |\n", kFaultTargets[t],
                  fmt(trials[t].rate / step, "%.0f").c_str(), gaps,
                  fmt(removed_samples ? 100.0 * filled_samples / removed_samples : kNaN, "%.1f%%").c_str(),
                  mean(0).c_str(), mean(1).c_str(), mean(2).c_str(), mean(3).c_str(),
                  fmt(best > 0 ? sum[3] / best : kNaN).c_str(),
                  fmt(filled ? 100.0 * band / filled : kNaN, "%.0f%%").c_str());
    }
  std::printf("\n");
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : GAPLESS_SOURCE_DIR "/docs/figures";
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  Result<Trial> balance = load(kBalance);
  if (!balance) {
    std::fprintf(stderr, "bench_accuracy: %s (set GAPLESS_DATA)\n", balance.error().c_str());
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto lap = [&](const char* what) {
    std::fprintf(stderr, "%s done at %.1f s\n", what,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  };
  // GAPLESS_BENCH_ONLY=paper stops after section 1 (for quick iterations on
  // the method); GAPLESS_BENCH_ONLY=3 runs section 3 alone.
  const char* only_env = std::getenv("GAPLESS_BENCH_ONLY");
  const std::string only = only_env ? only_env : "";
  // Sections 3-7, in the order of the whole run; GAPLESS_BENCH_ONLY=N runs
  // section N alone.
  const struct {
    const char* only;
    void (*run)();
    const char* what;
  } later[] = {{"3", multigap, "multi-gap"},
               {"4", training_section, "training"},
               {"5", short_crops_section, "short crops"},
               {"6", faults_section, "faults"},
               {"7", rates_section, "rates"}};
  for (const auto& section : later)
    if (only == section.only) {
      section.run();
      lap(section.what);
      return 0;
    }
  paper_protocol(*balance);
  lap("paper protocol");
  if (only == "paper") return 0;
  std::printf("## 2. Figures 4, 6, 7 of Federolf (2013) on the balance trial\n\n");
  figure4(*balance, out_dir);
  lap("figure 4");
  figure6(*balance, out_dir);
  lap("figure 6");
  figure7(*balance, out_dir);
  lap("figure 7");
  for (const auto& section : later) {
    section.run();
    lap(section.what);
  }
  return 0;
}
