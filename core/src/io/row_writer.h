// Writing data rows, shared by the text writers. The preservation rule lives
// here: a value that is bit-identical to the one parsed from its original
// cell is written with the original text, and so is a measured coordinate of
// a partly present triplet and a missing cell left unfilled; a filled value
// is formatted with the file's decimals.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gapless/trial.h"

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

// Bytes to reserve for a file written back from its source rows: the source
// text itself, and an eighth more for the cells a fill lengthens, so that the
// output is not copied into a larger buffer as it grows.
std::size_t source_rows_capacity(const SourceInfo& source);

// Appends `lines` joined by `eol`, each followed by `eol`.
void append_lines(std::string& out, const std::vector<std::string>& lines, std::string_view eol);

// Appends the frame's source line with only changed cells rewritten; cells
// other than frame/time/coordinates are copied. Every cell that was not
// filled keeps its text, missing ones included ("NaN", "-1.#IND", "");
// `missing` is written only for a value that became missing. (The whole rule
// is at append_coordinate in row_writer.cpp.)
void append_source_row(std::string& out, const Trial& trial, std::size_t frame,
                       const NumberFormat& format, std::string_view missing,
                       std::vector<std::string_view>& scratch);

// Appends a freshly laid out row: [frame] [time] x1 y1 z1 ... joined by
// `delimiter`. Original texts (trimmed) are reused where the values are
// unchanged and the source rows line up. With no times in the trial, time is
// (frame index) / rate, or empty when the rate is unknown.
void append_fresh_row(std::string& out, const Trial& trial, std::size_t frame, char delimiter,
                      bool with_frame, bool with_time, const NumberFormat& format,
                      std::string_view missing, std::vector<std::string_view>& scratch);

// trial.xyz with the measured coordinates of partly present source triplets
// put back where a fill replaced them, for writers that do not go through
// the source rows (a TRC converted to C3D, or to QTM's mm): there too a fill
// writes only the coordinates the file lacked. Unfilled samples stay NaN.
std::vector<double> measured_xyz(const Trial& trial);

}  // namespace gapless::rows
