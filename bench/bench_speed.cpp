// Speed benchmark (native), the cases of docs/speed.md:
//  case 1  the paper's balance trial, LKNE deleted for its last 50 %, pca
//  case 2  kineticstoolkit/sprintbasket.c3d (most gaps in the data), pca R2 and auto
//  case 3  120 000 frames x 60 markers made from real data, 30 markers with a real
//          gap pattern (walkingOptiTrack.c3d) repeated, pca R2
// Prints medians over repeated runs. `make-case3 OUT.csv` writes case 3 as a
// CSV so the WebAssembly benchmarks time the very same input
// (`--case3-file OUT.csv` then reads it back here too). `--json` prints one
// machine-readable object instead of the table (bench/web/run-speed.mjs).
//
//   gapless_bench_speed [RUNS] [--no-case3]
//   gapless_bench_speed [--runs N] [--case 1,2,3] [--case3-file F.csv] [--json]
//   gapless_bench_speed make-case3 OUT.csv
//   gapless_bench_speed ingredients [RUNS]   what each ingredient of the
//       methods costs, relative to pca (the balance trial)
//   gapless_bench_speed progress FILE [METHOD [THREADS [--trace]]]   how
//       often a fill reports its progress: updates, the longest wait between
//       two (from the start to the end of the fill), the fill's time;
//       THREADS as the CLI's --threads (default 1); --trace prints every
//       update with its time, to see where the time goes
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench_util.h"
#include "gapless/fill.h"
#include "gapless/gaps.h"
#include "gapless/io.h"

using namespace gapless;

namespace {

using bench::data_dir;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double g_open_ms = 0;  // read_trial of the last file loaded (what the page calls "open")

// One copy of the file in memory (bench::read_file), so the peak RSS of
// case 3 is not inflated by the benchmark's own loading.
Trial load_path(const std::string& path) {
  const std::string bytes = bench::read_file(path).value_or(std::string());
  const auto t0 = std::chrono::steady_clock::now();
  Result<Trial> t = read_trial(bytes);
  g_open_ms = ms_since(t0);
  if (!t) {
    std::fprintf(stderr, "bench: %s: %s (set GAPLESS_DATA)\n", path.c_str(), t.error().c_str());
    std::exit(1);
  }
  return std::move(*t);
}

Trial load(const std::string& rel) { return load_path(data_dir() + "/" + rel); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Trial balance_case() {
  Trial t = load("federolf2013/OneLegBalancing_18seconds_noGaps.trc");
  int m = 0;
  while (t.markers[m] != "LKNE") ++m;
  const int frames = static_cast<int>(t.num_frames());
  for (int f = frames / 2; f < frames; ++f)
    for (int a = 0; a < 3; ++a) t.at(f, m, a) = kNaN;
  return t;
}

// The balance trial tiled in time (every other copy reversed, so it stays
// continuous; each copy offset by 0.5 mm), 23 markers replicated 25 mm away with
// 0.2 mm noise to reach 60, and walkingOptiTrack's gap pattern imposed on 30 of
// them (pattern marker i % 12, shifted 997 frames per reuse, repeated in time).
Trial case3() {
  const Trial base = load("federolf2013/OneLegBalancing_18seconds_noGaps.trc");
  const Trial pattern = load("kineticstoolkit/walkingOptiTrack.c3d");
  const int bf = static_cast<int>(base.num_frames()), bm = static_cast<int>(base.num_markers());
  const int frames = 120000, markers = 60;
  Trial t;
  t.rate = base.rate;
  t.units = base.units;
  for (int m = 0; m < markers; ++m)
    t.markers.push_back(m < bm ? base.markers[m] : base.markers[m - bm] + "_2");
  t.xyz.resize(static_cast<size_t>(frames) * markers * 3);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.2);
  for (int f = 0; f < frames; ++f) {
    const int copy = f / bf, k = f % bf, src = copy % 2 ? bf - 1 - k : k;
    t.frame_numbers.push_back(f + 1);
    t.times.push_back(f / t.rate);
    for (int m = 0; m < markers; ++m)
      for (int a = 0; a < 3; ++a) {
        const int sm = m < bm ? m : m - bm;
        double v = base.at(src, sm, a) + (a == 0 ? 0.5 * copy : 0.0);
        if (m >= bm) v += (a < 2 ? 25.0 : 0.0) + noise(rng);
        t.at(f, m, a) = v;
      }
  }
  const int pf = static_cast<int>(pattern.num_frames()),
            pm = static_cast<int>(pattern.num_markers());
  for (int i = 0; i < 30; ++i) {
    const int m = 2 * i, source = i % pm, shift = 997 * (i / pm);
    for (int f = 0; f < frames; ++f)
      if (pattern.missing((f + shift) % pf, source))
        for (int a = 0; a < 3; ++a) t.at(f, m, a) = kNaN;
  }
  return t;
}

double peak_rss_mb() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Also leaves the last filled trial in `filled` (for timing the write).
double median_ms(const Trial& gapped, const FillOptions& opt, int runs, FillReport* last,
                 std::vector<double>* sorted, Trial* filled) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    Trial t = gapped;
    const auto t0 = std::chrono::steady_clock::now();
    Result<FillReport> r = fill(t, opt);
    const auto t1 = std::chrono::steady_clock::now();
    if (!r) {
      std::fprintf(stderr, "fill failed: %s\n", r.error().c_str());
      std::exit(1);
    }
    *last = *r;
    if (i + 1 == runs) *filled = std::move(t);
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  *sorted = ms;
  return ms[ms.size() / 2];
}

struct Row {
  const char* id;      // stable key for the JSON consumers, e.g. "1-pca-r2"
  const char* name;    // the table's label
  const char* method;  // as the page and the CLI spell it
};

bool g_json = false;
bool g_first_row = true;

void row(const Row& what, const Trial& t, const FillOptions& opt, int runs) {
  FillReport r;
  std::vector<double> all;
  Trial filled;
  const double ms = median_ms(t, opt, runs, &r, &all, &filled);
  const auto w0 = std::chrono::steady_clock::now();
  const Result<std::string> written = write_trial(filled);
  const double write_ms = ms_since(w0);
  if (!written) {
    std::fprintf(stderr, "write failed: %s\n", written.error().c_str());
    std::exit(1);
  }
  int markers = 0, last = -1;
  for (const GapResult& g : r.gaps) markers += g.gap.marker != last, last = g.gap.marker;
  if (g_json) {
    std::printf(
        "%s\n    {\"id\": \"%s\", \"name\": \"%s\", \"method\": \"%s\", \"frames\": %zu, "
        "\"markers\": %zu, \"gappedMarkers\": %d, \"gaps\": %zu, \"filled\": %d, "
        "\"runs\": %d, \"medianMs\": %.4f, \"minMs\": %.4f, \"maxMs\": %.4f, "
        "\"openMs\": %.3f, \"writeMs\": %.3f}",
        g_first_row ? "" : ",", what.id, what.name, what.method, t.num_frames(), t.num_markers(),
        markers, r.gaps.size(), r.filled_count(), runs, ms, all.front(), all.back(), g_open_ms,
        write_ms);
    g_first_row = false;
  } else {
    std::printf("| %s | %zu x %zu | %d | %zu | %d | %.1f | %.2f | %d |\n", what.name,
                t.num_frames(), t.num_markers(), markers, r.gaps.size(), r.filled_count(), ms,
                markers ? ms / markers : 0.0, runs);
  }
  std::fflush(stdout);
}

int usage() {
  std::fprintf(
      stderr,
      "usage: gapless_bench_speed [RUNS] [--no-case3]\n"
      "       gapless_bench_speed [--runs N] [--case 1,2,3] [--case3-file F.csv] [--json]\n"
      "       gapless_bench_speed make-case3 OUT.csv\n"
      "       gapless_bench_speed progress FILE [METHOD [THREADS [--trace]]]\n"
      "       gapless_bench_speed ingredients [RUNS]\n");
  return 2;
}

}  // namespace

// What each ingredient of the methods costs (issue 15's question, for the
// speed budget): the balance trial with LKNE deleted after 430 and after
// 2150 of its 4300 frames, the median fill time of each variant over RUNS
// runs, and its ratio to the published pca (R2, truncated PCA, no
// validation). Variants differ from the one above them by one ingredient.
int ingredients_report(int runs) {
  const Trial full = load("federolf2013/OneLegBalancing_18seconds_noGaps.trc");
  int lkne = 0;
  while (full.markers[lkne] != "LKNE") ++lkne;
  struct Variant {
    const char* name;
    FillOptions o;
  };
  std::vector<Variant> variants;
  auto add = [&](const char* name, Method m, bool validate, Solver solver, bool blend) {
    FillOptions o;
    o.method = m, o.validate = validate, o.solver = solver, o.blend = blend;
    variants.push_back({name, o});
  };
  add("pca (R2, truncated PCA: the published method)", Method::Pca, false, Solver::Ridge, true);
  add("local, truncated PCA in the segment frame, no border blending", Method::Local, false,
      Solver::Pca, false);
  add("local, ridge instead of truncated PCA, no border blending", Method::Local, false,
      Solver::Ridge, false);
  add("local as it runs (ridge, borders blended)", Method::Local, false, Solver::Ridge, true);
  add("blend (pca with ridge + local, averaged)", Method::Blend, false, Solver::Ridge, true);
  add("pca with its self-validation", Method::Pca, true, Solver::Ridge, true);
  add("auto (7 candidates, validated; the default)", Method::Auto, true, Solver::Ridge, true);
  std::printf(
      "| variant | LKNE from 430: median ms | x pca | LKNE from 2150: median ms | x pca |\n"
      "|---|---|---|---|---|\n");
  std::vector<std::vector<double>> ms(variants.size());
  for (int keep : {430, 2150}) {
    Trial t = full;
    for (size_t f = keep; f < t.num_frames(); ++f)
      for (int a = 0; a < 3; ++a) t.at(f, lkne, a) = kNaN;
    for (size_t v = 0; v < variants.size(); ++v) {
      FillReport r;
      std::vector<double> all;
      Trial filled;
      const int n = variants[v].o.method == Method::Auto || variants[v].o.validate
                        ? std::max(1, runs / 4)
                        : runs;
      ms[v].push_back(median_ms(t, variants[v].o, n, &r, &all, &filled));
    }
  }
  for (size_t v = 0; v < variants.size(); ++v)
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f |\n", variants[v].name, ms[v][0],
                ms[v][0] / ms[0][0], ms[v][1], ms[v][1] / ms[0][1]);
  return 0;
}

// The progress a page or a batch shows: how long it can stall.
int progress_report(const char* path, const char* method, int threads, bool trace) {
  const std::optional<std::string> bytes = bench::read_file(path);
  if (!bytes) return usage();
  Result<Trial> t = read_trial(*bytes);
  if (!t.ok()) {
    std::fprintf(stderr, "%s\n", t.error().c_str());
    return 1;
  }
  FillOptions o;
  if (method && !parse_method(method, &o.method)) return usage();
  o.threads = threads;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  Clock::time_point last = start;
  int updates = 0, final_done = 0, final_total = 0;
  std::vector<std::pair<double, std::string>> waits;  // every wait and the update ending it
  Result<FillReport> r = fill(*t, o, [&](int done, int total, const std::string& what) {
    const Clock::time_point now = Clock::now();
    waits.push_back({std::chrono::duration<double>(now - last).count(), what});
    if (trace)
      std::printf("  %8.3f s  %d of %d  %s\n", std::chrono::duration<double>(now - start).count(),
                  done, total, what.c_str());
    last = now;
    ++updates;
    final_done = done, final_total = total;
  });
  const Clock::time_point end = Clock::now();
  waits.push_back({std::chrono::duration<double>(end - last).count(), "the end of the fill"});
  if (!r.ok()) {
    std::fprintf(stderr, "%s\n", r.error().c_str());
    return 1;
  }
  // Longest first; of equal waits, the earliest.
  std::stable_sort(waits.begin(), waits.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::printf("%s (%s): %d updates (last %d of %d), longest wait %.2f s (before %s), fill %.2f s\n",
              path, method_name(o.method), updates, final_done, final_total, waits[0].first,
              waits[0].second.c_str(), std::chrono::duration<double>(end - start).count());
  int over = 0;
  for (const auto& w : waits) over += w.first > 0.5;
  std::printf("  waits over 0.5 s: %d of %zu; longest:", over, waits.size());
  for (size_t i = 0; i < waits.size() && i < 5; ++i)
    std::printf(" %.2f s (before %s)%s", waits[i].first, waits[i].second.c_str(),
                i + 1 < std::min<size_t>(5, waits.size()) ? "," : "\n");
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "ingredients")
    return ingredients_report(argc > 2 ? std::max(1, std::atoi(argv[2])) : 21);
  if (argc > 2 && std::string(argv[1]) == "progress")
    return progress_report(argv[2], argc > 3 ? argv[3] : nullptr,
                           argc > 4 ? std::max(1, std::atoi(argv[4])) : 1,
                           argc > 5 && std::string(argv[5]) == "--trace");
  if (argc > 2 && std::string(argv[1]) == "make-case3") {
    const Trial t = case3();
    std::FILE* out = std::fopen(argv[2], "wb");
    if (!out) return 1;
    std::fprintf(out, "Frame,Time");
    for (const std::string& m : t.markers)
      std::fprintf(out, ",%s_X,%s_Y,%s_Z", m.c_str(), m.c_str(), m.c_str());
    std::fprintf(out, "\n");
    for (size_t f = 0; f < t.num_frames(); ++f) {
      std::fprintf(out, "%zu,%.5f", f + 1, t.times[f]);
      for (size_t i = 0; i < t.num_markers() * 3; ++i) {
        const double v = t.xyz[f * t.num_markers() * 3 + i];
        if (std::isnan(v))
          std::fprintf(out, ",");
        else
          std::fprintf(out, ",%.3f", v);
      }
      std::fprintf(out, "\n");
    }
    std::fclose(out);
    return 0;
  }
  int runs = 21;
  bool cases[4] = {false, true, true, true};
  std::string case3_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--json") {
      g_json = true;
    } else if (a == "--no-case3") {
      cases[3] = false;
    } else if (a == "--runs" && has_value) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--case" && has_value) {
      cases[1] = cases[2] = cases[3] = false;
      for (const char* c = argv[++i]; *c; ++c)
        if (*c >= '1' && *c <= '3')
          cases[*c - '0'] = true;
        else if (*c != ',')
          return usage();
    } else if (a == "--case3-file" && has_value) {
      case3_file = argv[++i];
    } else if (!a.empty() && a[0] >= '0' && a[0] <= '9') {
      runs = std::max(1, std::atoi(a.c_str()));
    } else {
      return usage();
    }
  }
  if (g_json)
    std::printf("{\n  \"runs\": %d,\n  \"rows\": [", runs);
  else
    std::printf(
        "| case | frames x markers | gapped markers | gaps | filled | median ms | ms per gapped "
        "marker | runs |\n|---|---|---|---|---|---|---|---|\n");
  FillOptions pca, auto_opt, r1, p2013;
  for (FillOptions* o : {&pca, &r1, &p2013}) o->method = Method::Pca, o->validate = false;
  auto_opt.method = Method::Auto;
  r1.strategy = Strategy::R1;
  p2013.method = Method::Pca2013;
  p2013.near = {"LTIB", "LTHI"};
  p2013.second = {"LANK", "LASIS"};
  if (cases[1]) {
    const Trial c1 = balance_case();
    row({"1-pca-r2", "1: balance, pca R2", "pca R2"}, c1, pca, runs);
    row({"1-pca-r1", "1: balance, pca R1", "pca R1"}, c1, r1, runs);
    row({"1-pca2013", "1: balance, pca2013", "pca2013"}, c1, p2013, runs);
  }
  if (cases[2]) {
    const Trial c2 = load("kineticstoolkit/sprintbasket.c3d");
    row({"2-pca-r2", "2: sprintbasket, pca R2", "pca R2"}, c2, pca, runs);
    row({"2-auto", "2: sprintbasket, auto", "auto"}, c2, auto_opt, std::max(1, runs / 4));
  }
  if (cases[3]) {
    const Trial c3 = case3_file.empty() ? case3() : load_path(case3_file);
    if (case3_file.empty()) g_open_ms = 0;  // built in memory, not read
    row({"3-pca-r2", "3: 120k x 60, pca R2", "pca R2"}, c3, pca, std::min(runs, 3));
  }
  if (g_json)
    std::printf("\n  ],\n  \"peakRssMb\": %.1f\n}\n", peak_rss_mb());
  else
    std::printf("\npeak resident memory: %.0f MB\n", peak_rss_mb());
  return 0;
}
