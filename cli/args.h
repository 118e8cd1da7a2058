// The command line: commands, their own flags, and the fill options, which
// come from the core's option table (gapless/options.h).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gapless/fill.h"
#include "gapless/io.h"

namespace gapless::cli {

struct UsageError {
  std::string message;
};

// The usage text, fill options included.
std::string usage();

// Positional arguments and --flag value pairs of one command.
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> flags;
  // Fill options in the order given (flag without "--", value text).
  std::vector<std::pair<std::string, std::string>> fill;
  gapless::ReadOptions read;  // --zeros-missing
  std::vector<std::string> train;  // --train FILE...: every file up to the next option
  bool has(const std::string& flag) const { return flags.count(flag) != 0; }
  std::string get(const std::string& flag) const;
};

// argv[2...] of a command: `switches` and `valued` are its own flags; with
// `fill_options`, the fill options are accepted too; with `train`, --train
// and the files after it. Throws UsageError.
Args parse_args(int argc, char** argv, const std::vector<std::string>& switches,
                const std::vector<std::string>& valued, bool fill_options, bool train = false);

// The core's defaults with the command line's fill options applied.
gapless::FillOptions fill_options(const Args& args);
// Threads per file: --threads N, else the machine's cores (at most 8) shared
// among `jobs` files filled at a time.
int threads(const Args& args, int jobs);
// The cores (at most 8) shared among `jobs` files filled at once.
int default_threads(int jobs);

// A whole number from a flag's text. Throws UsageError.
int whole_number(const std::string& flag, const std::string& text);

}  // namespace gapless::cli
