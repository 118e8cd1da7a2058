// Checks and naming shared by the TRC and CSV readers.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "gapless/trial.h"

namespace gapless::reader {

// Spelling of missing cells the file uses most ("" or e.g. "NaN"): what a
// writer uses for a cell that becomes missing.
class MissingSpelling {
 public:
  void add(std::string_view cell);
  void add_empty() { ++empty_; }
  std::string most_common() const { return other_ > empty_ ? spelling_ : std::string(); }

 private:
  std::size_t empty_ = 0, other_ = 0;
  std::string spelling_;
};

// "" when the file holds something; else the message for an empty one:
// "empty file (0 bytes)" or "empty file: it holds only whitespace".
std::string empty_message(std::string_view bytes);

// "" when frames x markers x 3 doubles are justified by an input of `bytes`
// bytes, else an error naming `line` (the widest row). A dense file has at
// least one byte per cell; only ragged rows (one long row, many short ones)
// can ask for far more, and that must not become a huge allocation.
std::string check_size(std::size_t frames, std::size_t markers, std::size_t bytes,
                       std::size_t line);

// Names empty entries "Unnamed_<n>" (n = 1-based marker number, as in the X<n>
// labels of a TRC) and makes duplicates unique by appending "_2", "_3", ...
// with a warning: real Vicon/EVaRT exports do contain duplicate labels, and
// refusing them would refuse real data. The file's own header is still
// written back verbatim.
void name_markers(std::vector<std::string>& names, std::vector<std::string>& warnings);

// The rows whose `flags` are set, in the file's frame numbers: "frames
// 12-41, 50 (31 frames)". At most a few ranges are listed, then how many more.
std::string describe_frames(const Trial& trial, const std::vector<bool>& flags);

// Every text reader's last step. Warns, one warning per marker, where a
// triplet is only partly present (a number beside an empty, NaN or absent
// cell), then makes all three coordinates of such a sample missing
// (normalize_missing). The rule for those samples: a fill writes only the
// missing coordinates; the measured ones keep their text (row_writer.cpp).
void finish_missing(Trial& trial);

// TRC: markers that sit at exactly 0, 0, 0. By default these are positions
// (synthetic files put markers at the origin) and get a warning per marker
// naming the frames; with `as_missing` they become missing (some exporters
// write a gap as zeros), also with a warning.
void zero_triplets(Trial& trial, bool as_missing);

}  // namespace gapless::reader
