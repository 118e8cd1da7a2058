// Speed benchmark (native), the cases of the project's speed issue:
//  case 1  the paper's balance trial, LKNE deleted for its last 50 %, pca
//  case 2  kineticstoolkit/sprintbasket.c3d (most gaps in the data), pca R2 and auto
//  case 3  120 000 frames x 60 markers made from real data, 30 markers with a real
//          gap pattern (walkingOptiTrack.c3d) repeated, pca R2
// Prints medians over repeated runs. `make-case3 OUT.csv` writes case 3 as a
// CSV so the WebAssembly benchmarks time the very same input.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fill.h"
#include "gaps.h"
#include "io.h"

using namespace gapless;

namespace {

std::string data_dir() {
  const char* env = std::getenv("GAPLESS_DATA");
  return env && *env ? env : GAPLESS_DEFAULT_DATA;
}

Trial load(const std::string& rel) {
  std::ifstream in(data_dir() + "/" + rel, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  Result<Trial> t = read_trial(ss.str());
  if (!t) {
    std::fprintf(stderr, "bench: %s: %s (set GAPLESS_DATA)\n", rel.c_str(), t.error().c_str());
    std::exit(1);
  }
  return *t;
}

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
  const int pf = static_cast<int>(pattern.num_frames()), pm = static_cast<int>(pattern.num_markers());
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

double median_ms(const Trial& gapped, const FillOptions& opt, int runs, FillReport* last) {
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
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void row(const char* name, const Trial& t, const FillOptions& opt, int runs) {
  FillReport r;
  const double ms = median_ms(t, opt, runs, &r);
  int markers = 0, last = -1;
  for (const GapResult& g : r.gaps) markers += g.gap.marker != last, last = g.gap.marker;
  std::printf("| %s | %zu x %zu | %d | %zu | %d | %.1f | %.2f | %d |\n", name, t.num_frames(),
              t.num_markers(), markers, r.gaps.size(), r.filled_count(), ms,
              markers ? ms / markers : 0.0, runs);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 && std::string(argv[1]) == "make-case3") {
    const Trial t = case3();
    std::FILE* out = std::fopen(argv[2], "wb");
    if (!out) return 1;
    std::fprintf(out, "Frame,Time");
    for (const std::string& m : t.markers) std::fprintf(out, ",%s_X,%s_Y,%s_Z", m.c_str(), m.c_str(), m.c_str());
    std::fprintf(out, "\n");
    for (size_t f = 0; f < t.num_frames(); ++f) {
      std::fprintf(out, "%zu,%.5f", f + 1, t.times[f]);
      for (size_t i = 0; i < t.num_markers() * 3; ++i) {
        const double v = t.xyz[f * t.num_markers() * 3 + i];
        if (std::isnan(v)) std::fprintf(out, ",");
        else std::fprintf(out, ",%.3f", v);
      }
      std::fprintf(out, "\n");
    }
    std::fclose(out);
    return 0;
  }
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 21;
  std::printf("| case | frames x markers | gapped markers | gaps | filled | median ms | ms per gapped "
              "marker | runs |\n|---|---|---|---|---|---|---|---|\n");
  FillOptions pca, auto_opt, r1, p2013;
  auto_opt.method = Method::Auto;
  r1.strategy = Strategy::R1;
  p2013.method = Method::Pca2013;
  p2013.near = {"LTIB", "LTHI"};
  p2013.second = {"LANK", "LASIS"};
  const Trial c1 = balance_case();
  row("1: balance, pca R2", c1, pca, runs);
  row("1: balance, pca R1", c1, r1, runs);
  row("1: balance, pca2013", c1, p2013, runs);
  const Trial c2 = load("kineticstoolkit/sprintbasket.c3d");
  row("2: sprintbasket, pca R2", c2, pca, runs);
  row("2: sprintbasket, auto", c2, auto_opt, std::max(1, runs / 4));
  if (argc > 2 && std::string(argv[2]) == "--no-case3") return 0;
  const Trial c3 = case3();
  row("3: 120k x 60, pca R2", c3, pca, 3);
  std::printf("\npeak resident memory: %.0f MB\n", peak_rss_mb());
  return 0;
}
