#include "args.h"

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <thread>

#include "gapless/options.h"

namespace gapless::cli {

using gapless::OptionKind;
using gapless::OptionSpec;

std::string usage() {
  return "usage:\n"
         "  gapless info FILE [--json] [--zeros-missing]\n"
         "  gapless fill FILE -o OUT [fill options] [--report REPORT.json]\n"
         "  gapless fill FILE|FOLDER... -o OUTDIR/ [fill options] [--report REPORTDIR]\n"
         "               [--jobs N] [--force]\n"
         "    (folders are searched recursively; outputs keep their relative paths; an\n"
         "    output newer than its input, written by this version with these options, is\n"
         "    skipped unless --force; summary.csv in OUTDIR is merged under a lock)\n"
         "  gapless fill ... --train OTHER [OTHER...]\n"
         "    (the other trials' frames, matched by marker name, train the models and the\n"
         "    validation; only FILE's frames are written)\n"
         "  gapless evaluate FILE --marker NAME --keep-frames N [fill options] [--json]\n"
         "  fill and evaluate: --threads N        threads per file (default: the cores, at most\n"
         "                                       8, shared among the files --jobs fills at\n"
         "                                       once); the result is the same\n"
         "                                       for any N\n"
         "  gapless --version\n"
         "every command:\n"
         "  --zeros-missing                      TRC: a marker at exactly 0,0,0 is a gap\n"
         "fill options:\n" +
         gapless::options_usage();
}

std::string Args::get(const std::string& flag) const {
  auto it = flags.find(flag);
  return it == flags.end() ? "" : it->second;
}

Args parse_args(int argc, char** argv, const std::vector<std::string>& switches,
                const std::vector<std::string>& valued, bool fill_options, bool train) {
  Args a;
  auto listed = [](const std::vector<std::string>& list, const std::string& s) {
    for (const std::string& w : list)
      if (w == s) return true;
    return false;
  };
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    if (s.size() < 2 || s[0] != '-') {
      a.positional.push_back(s);
      continue;
    }
    if (s == "--zeros-missing") {  // every command reads files
      a.read.zeros_missing = true;
    } else if (train && s == "--train") {
      const size_t before = a.train.size();
      while (i + 1 < argc && !(argv[i + 1][0] == '-' && argv[i + 1][1] != '\0'))
        a.train.push_back(argv[++i]);
      if (a.train.size() == before) throw UsageError{"--train needs at least one FILE"};
    } else if (listed(switches, s)) {
      a.flags[s] = "1";
    } else if (listed(valued, s)) {
      if (i + 1 >= argc) throw UsageError{s + " needs a value"};
      a.flags[s] = argv[++i];
    } else if (const OptionSpec* spec = fill_options ? gapless::option_by_flag(s) : nullptr) {
      if (spec->kind == OptionKind::Switch) {
        a.fill.push_back({spec->flag, "1"});
      } else {
        if (i + 1 >= argc) throw UsageError{s + " needs a value"};
        a.fill.push_back({spec->flag, argv[++i]});
      }
    } else if (fill_options && s.rfind("--no-", 0) == 0 && gapless::option_by_flag(s.substr(5)) &&
               gapless::option_by_flag(s.substr(5))->kind == OptionKind::Switch) {
      a.fill.push_back({s.substr(5), "0"});
    } else {
      throw UsageError{"unknown option " + s};
    }
  }
  return a;
}

int threads(const Args& a, int jobs) {
  if (a.has("--threads")) {
    const int n = whole_number("--threads", a.get("--threads"));
    if (n < 1) throw UsageError{"--threads expects a whole number >= 1"};
    return n;
  }
  return default_threads(jobs);
}

int default_threads(int jobs) {
  constexpr int kMostByDefault = 8;
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(kMostByDefault, cores) / std::max(1, jobs));
}

gapless::FillOptions fill_options(const Args& a) {
  gapless::FillOptions o = gapless::default_options();
  for (const auto& [flag, text] : a.fill) {
    const std::string error = gapless::set_option_text(o, *gapless::option_by_flag(flag), text);
    if (!error.empty()) throw UsageError{error};
  }
  const std::string bad = gapless::check_options(o);
  if (!bad.empty()) throw UsageError{bad};
  return o;
}

int whole_number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || v != std::floor(v) || std::fabs(v) > 2147483647)
    throw UsageError{flag + " expects a whole number, got '" + text + "'"};
  return static_cast<int>(v);
}

}  // namespace gapless::cli
