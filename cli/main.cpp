// gapless: the command-line tool over the core (info, fill, evaluate).
// Exit codes: 0 ok, 1 bad input (unreadable or malformed file, write failure),
// 2 bad usage or options, 3 fill finished but some gaps were left unfilled.
// One file's fill is fill_file.cpp's, a batch's batch.cpp's.
#include <fcntl.h>
#include <malloc.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "batch.h"
#include "files.h"
#include "fill_file.h"
#include "gapless/evaluate.h"
#include "gapless/fill.h"
#include "gapless/gaps.h"
#include "gapless/io.h"
#include "gapless/json.h"
#include "gapless/options.h"
#include "gapless/report.h"

namespace {

using namespace gapless;

using cli::fail;
using cli::kBadInput;
using cli::kOk;
using cli::kUnfilled;
using cli::kUsage;
using cli::read_input;

bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

using cli::is_dir;

using cli::UsageError;

int cmd_info(int argc, char** argv) {
  const cli::Args a = cli::parse_args(argc, argv, {"--json"}, {}, false);
  if (a.positional.size() != 1) throw UsageError{"info takes one FILE"};
  Trial t;
  int code = 0;
  if (!read_input(a.positional[0], a.read, &t, &code)) return code;
  const std::vector<Gap> gaps = find_gaps(t);
  const double missing = missing_fraction(t);
  if (a.has("--json")) {
    std::ostringstream o;
    o << "{\"markers\":[";
    for (size_t i = 0; i < t.markers.size(); ++i) o << (i ? "," : "") << json_string(t.markers[i]);
    o << "],\"frames\":" << t.num_frames() << ",\"rate\":" << json_number(t.rate)
      << ",\"units\":" << json_string(t.units) << ",\"missing_fraction\":" << json_number(missing)
      << ",\"gaps\":[";
    for (size_t i = 0; i < gaps.size(); ++i)
      o << (i ? "," : "") << "{\"marker\":" << json_string(t.markers[gaps[i].marker])
        << ",\"start\":" << gaps[i].start << ",\"end\":" << gaps[i].end
        << ",\"first_frame\":" << file_frame(t, gaps[i].start)
        << ",\"last_frame\":" << file_frame(t, gaps[i].end) << "}";
    o << "]}\n";
    std::cout << o.str();
    return kOk;
  }
  std::printf(
      "markers  %zu\nframes   %zu\nrate     %g Hz\nunits    %s\nmissing  %.2f %%\ngaps     %zu\n",
      t.num_markers(), t.num_frames(), t.rate, t.units.c_str(), 100 * missing, gaps.size());
  if (!gaps.empty())
    std::printf("\n%-24s %8s %8s %8s  %s\n", "marker", "first", "last", "length", "edge");
  for (const Gap& g : gaps)
    std::printf("%-24s %8s %8s %8d  %s\n", t.markers[g.marker].c_str(),
                file_frame(t, g.start).c_str(), file_frame(t, g.end).c_str(), g.length(),
                g.at_start && g.at_end ? "whole trial"
                : g.at_start           ? "start"
                : g.at_end             ? "end"
                                       : "");
  return kOk;
}

int cmd_fill(int argc, char** argv) {
  const cli::Args a =
      cli::parse_args(argc, argv, {"--force"}, {"-o", "--report", "--jobs", "--threads"}, true, true);
  if (a.positional.empty()) throw UsageError{"fill takes FILE (or several FILEs or FOLDERs and -o DIR)"};
  if (!a.has("-o")) throw UsageError{"fill needs -o OUT"};
  FillOptions opt = cli::fill_options(a);
  const std::string out = a.get("-o");
  bool batch = a.positional.size() > 1 || out.back() == '/' || is_dir(out) || a.has("--jobs") ||
               a.has("--force");
  for (const std::string& in : a.positional) batch |= is_dir(in);
  // Training trials are inputs too: no output may overwrite one.
  std::vector<std::string> inputs = a.positional;
  inputs.insert(inputs.end(), a.train.begin(), a.train.end());
  std::vector<cli::TrainingFile> train;
  if (!a.train.empty()) {
    int code = 0;
    if (!cli::read_training(a.train, a.read, &train, &code)) return code;
  }
  const std::vector<cli::TrainingFile>* training = a.train.empty() ? nullptr : &train;
  int jobs = 1;
  if (a.has("--jobs")) {
    jobs = cli::whole_number("--jobs", a.get("--jobs"));
    if (jobs < 1) throw UsageError{"--jobs expects a whole number >= 1"};
  }
  opt.threads = cli::threads(a, jobs);
  if (!batch) {
    std::vector<cli::Output> outputs = {{"-o", out}};
    if (a.has("--report")) outputs.push_back({"--report", a.get("--report")});
    const std::string conflict = cli::path_conflict(inputs, outputs);
    if (!conflict.empty()) return cli::fail(kUsage, conflict);
    SummaryRow row;
    return cli::fill_one(a.positional[0], out, a.get("--report"), opt, a.read, true, &row,
                         training);
  }
  // Batch: -o (and --report) name folders.
  cli::BatchOptions b;
  b.out_dir = out.size() > 1 && out.back() == '/' ? out.substr(0, out.size() - 1) : out;
  b.report_dir = a.get("--report");
  if (b.report_dir.size() > 1 && b.report_dir.back() == '/') b.report_dir.pop_back();
  b.force = a.has("--force");
  b.jobs = jobs;
  b.threads = a.has("--threads") ? opt.threads : 0;
  for (const std::string& d : {b.out_dir, b.report_dir})
    if (!d.empty() && exists(d) && !is_dir(d))
      return cli::fail(kUsage, d + ": with several inputs or a folder, -o and --report name folders");
  b.train = training;
  b.train_paths = a.train;
  return cli::run_batch(a.positional, opt, a.read, b);
}

int cmd_evaluate(int argc, char** argv) {
  const cli::Args a =
      cli::parse_args(argc, argv, {"--json"}, {"--marker", "--keep-frames", "--threads"}, true);
  if (a.positional.size() != 1) throw UsageError{"evaluate takes one FILE"};
  if (!a.has("--marker") || !a.has("--keep-frames"))
    throw UsageError{"evaluate needs --marker NAME and --keep-frames N"};
  const int keep = cli::whole_number("--keep-frames", a.get("--keep-frames"));
  FillOptions opt = cli::fill_options(a);
  opt.threads = cli::threads(a, 1);
  Trial t;
  int code = 0;
  if (!read_input(a.positional[0], a.read, &t, &code)) return code;
  Result<Evaluation> ev = evaluate_deletion(t, a.get("--marker"), keep, opt);
  if (!ev) return fail(kUsage, ev.error());
  const char* axes = "XYZ";
  if (a.has("--json")) {
    std::ostringstream s;
    s << "{\"marker\":" << json_string(a.get("--marker")) << ",\"keep_frames\":" << keep
      << ",\"method\":" << json_string(method_name(opt.method)) << ",\"compared\":" << ev->compared
      << ",\"unfilled\":" << ev->unfilled << ",\"mean_abs\":[";
    for (int i = 0; i < 3; ++i) s << (i ? "," : "") << json_number(ev->mean_abs[i]);
    s << "],\"max_abs\":[";
    for (int i = 0; i < 3; ++i) s << (i ? "," : "") << json_number(ev->max_abs[i]);
    s << "],\"rom\":[";
    for (int i = 0; i < 3; ++i) s << (i ? "," : "") << json_number(ev->rom[i]);
    s << "],\"mean_euclidean\":" << json_number(ev->mean_euclid)
      << ",\"max_euclidean\":" << json_number(ev->max_euclid) << "}\n";
    std::cout << s.str();
  } else {
    std::printf("marker %s deleted in frames %s..%s (%d frames), method %s\n",
                a.get("--marker").c_str(), file_frame(t, keep).c_str(),
                file_frame(t, static_cast<int>(t.num_frames()) - 1).c_str(),
                ev->compared + ev->unfilled, method_name(opt.method));
    std::printf("%-5s %12s %10s %12s %10s\n", "axis", "mean abs", "% ROM", "max abs", "% ROM");
    for (int i = 0; i < 3; ++i) {
      const double rom = ev->rom[i] > 0 ? ev->rom[i] : 1;
      std::printf("%-5c %9.3f %-2s %9.2f %9.3f %-2s %9.2f\n", axes[i], ev->mean_abs[i],
                  t.units.c_str(), 100 * ev->mean_abs[i] / rom, ev->max_abs[i], t.units.c_str(),
                  100 * ev->max_abs[i] / rom);
    }
    std::printf("euclidean distance: mean %.3f %s, max %.3f %s\n", ev->mean_euclid, t.units.c_str(),
                ev->max_euclid, t.units.c_str());
  }
  if (ev->unfilled > 0) {
    for (const GapResult& g : ev->report.gaps)
      if (!g.filled)
        std::cerr << "gapless: " << t.markers[g.gap.marker] << ": " << gap_status(g) << "\n";
    return kUnfilled;
  }
  return kOk;
}

#ifdef __GLIBC__
// Asks for the heap in transparent huge pages (2 MiB), which Linux gives a
// region on request (THP "madvise", Debian's default). A run touches its
// input, the rows kept for writing back, the samples and the output once
// each, and a 4 KiB page fault cost about 20 us on the virtual machine of
// docs/speed.md: 4 700 of them were 95 ms of a 130 ms fill of the balance
// trial; with huge pages ~800 faults remain, and the run took 65 ms.
void prefer_huge_pages() {
  void* block = std::malloc(1 << 20);  // grows the heap by M_TOP_PAD (set before)
  if (block == nullptr) return;
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t from = (reinterpret_cast<std::uintptr_t>(block) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t to = reinterpret_cast<std::uintptr_t>(::sbrk(0)) & ~(kHuge - 1);
  if (to > from) ::madvise(reinterpret_cast<void*>(from), to - from, MADV_HUGEPAGE);
  std::free(block);
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // A fill allocates and frees matrices of frames x coordinates many times
  // (hundreds of MB each on a long trial). glibc hands such blocks back to
  // the kernel on every free, and the next allocation page-faults them in
  // again: on the 120 000-frame benchmark trial that was a third of auto's
  // time. Kept in the heap, they are reused (docs/speed.md).
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  prefer_huge_pages();
#endif
  if (argc < 2) {
    std::cerr << cli::usage();
    return kUsage;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "info") return cmd_info(argc, argv);
    if (cmd == "fill") return cmd_fill(argc, argv);
    if (cmd == "evaluate") return cmd_evaluate(argc, argv);
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << cli::usage();
      return kOk;
    }
    if (cmd == "--version") {
      std::cout << "gapless " << gapless::version() << "\n";
      return kOk;
    }
    throw UsageError{"unknown command '" + cmd + "'"};
  } catch (const UsageError& e) {
    std::cerr << "gapless: " << e.message << "\n" << cli::usage();
    return kUsage;
  } catch (const std::bad_alloc&) {
    return fail(kBadInput, "out of memory");
  }
}
