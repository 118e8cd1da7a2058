// One file through the fill: read, fill, write the output (in the format its
// name asks for) and the report; the CLI's printed summary; the check that no
// output overwrites an input or another output.
#pragma once

#include <string>
#include <vector>

#include "gapless/fill.h"
#include "gapless/io.h"
#include "gapless/report.h"

namespace gapless::cli {

// Exit codes: 0 ok, 1 bad input (unreadable or malformed file, write
// failure), 2 bad usage or options, 3 fill finished but some gaps were left
// unfilled.
constexpr int kOk = 0, kBadInput = 1, kUsage = 2, kUnfilled = 3;

// Prints "gapless: MESSAGE" to stderr (whole lines, safe from several
// threads) and returns `code`.
int fail(int code, const std::string& message);
void warn(const std::string& message);  // "gapless: warning: MESSAGE"

// `flag` ("--train ", say) goes before the message of a file that cannot be read.
bool read_input(const std::string& path, const ReadOptions& read, Trial* trial, int* code,
                const std::string& flag = "");

// Per gap, then the expected error against gap length per method.
void print_summary(const Trial& t, const FillReport& r);

// A --train trial, read once for every fill.
struct TrainingFile {
  std::string path;
  Trial trial;
};

// Reads the --train files; on the first that cannot be read, prints why,
// sets *code and returns false.
bool read_training(const std::vector<std::string>& paths, const ReadOptions& read,
                   std::vector<TrainingFile>* out, int* code);

// Reads, fills and writes one file; returns the exit code for it. `row` is
// its line of a batch's summary.csv. Prints the summary when `print`. With
// `train`, the fill trains on those trials too (fill_trained), except on
// the input itself if it is one of them.
int fill_one(const std::string& in, const std::string& out, const std::string& report_path,
             const FillOptions& opt, const ReadOptions& read, bool print, SummaryRow* row,
             const std::vector<TrainingFile>* train = nullptr);

// A path the command would write, and what it is for (in messages).
struct Output {
  std::string role, path;
};

// Every output against every input and every other output, before anything
// is written. Returns the refusal, or "" when all paths are distinct.
std::string path_conflict(const std::vector<std::string>& inputs,
                          const std::vector<Output>& outputs);

}  // namespace gapless::cli
