// Writing data rows, shared by the TRC and CSV writers. The preservation rule
// lives here: a value that is bit-identical to the one parsed from its original
// cell is written with the original text; a filled value is formatted with the
// file's decimals; a missing value is written as the format's missing text.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "trial.h"

namespace gapless::rows {

// True when trial.source.rows still line up with the trial (same frames and
// markers), so original cell texts can be looked up.
bool source_texts_usable(const Trial& trial);

// Formats values that have no usable original text.
class NumberFormat {
 public:
  explicit NumberFormat(const Trial& trial);
  void append(std::string& out, double value) const;
  int decimals() const { return decimals_; }

 private:
  int decimals_;
  bool exponent_;
  char exponent_char_;
};

// Appends `lines` joined by `eol`, each followed by `eol`.
void append_lines(std::string& out, const std::vector<std::string>& lines, std::string_view eol);

// Appends the frame's source line with only changed cells rewritten; cells
// other than frame/time/coordinates are copied. `keep_missing_text`: a cell
// that was missing and still is keeps its text (CSV) instead of becoming
// `missing` (TRC writes "" there).
void append_source_row(std::string& out, const Trial& trial, std::size_t frame,
                       const NumberFormat& format, std::string_view missing, bool keep_missing_text,
                       std::vector<std::string_view>& scratch);

// Appends a freshly laid out row: [frame] [time] x1 y1 z1 ... joined by
// `delimiter`. Original texts (trimmed) are reused where the values are
// unchanged and the source rows line up. With no times in the trial, time is
// (frame index) / rate, or empty when the rate is unknown.
void append_fresh_row(std::string& out, const Trial& trial, std::size_t frame, char delimiter,
                      bool with_frame, bool with_time, const NumberFormat& format,
                      std::string_view missing, std::vector<std::string_view>& scratch);

}  // namespace gapless::rows
