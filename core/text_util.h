// Text helpers shared by the TRC and CSV readers and writers: line and cell
// splitting over string_views (no copies, no iostreams), number parsing that
// accepts what lab files contain, and number formatting for filled samples.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gapless::text {

// The file's lines without their line endings. A final line ending does not
// start an extra (empty) line; `final_newline` records whether it was there.
struct Lines {
  std::vector<std::string_view> lines;
  std::string line_ending = "\n";  // "\r\n" or "\r" when the file used those
  bool final_newline = true;
};
Lines split_lines(std::string_view text);

// Splits on `delimiter` into `out` (cleared first). An empty line is one empty
// cell; a trailing delimiter yields a trailing empty cell, so joining the cells
// with the delimiter gives the line back.
void split_cells(std::string_view line, char delimiter, std::vector<std::string_view>& out);

// Cells up to and including the last one that is not blank (0 for a blank
// line); cheaper than splitting when only the width is needed.
std::size_t used_cells(std::string_view line, char delimiter);

// Strips spaces, tabs and stray carriage returns at both ends.
std::string_view trim(std::string_view s);

// True when the line holds nothing but delimiters and whitespace.
bool is_blank(std::string_view line, char delimiter);

// True for an empty text or one of only whitespace and line breaks.
bool only_whitespace(std::string_view s);

bool iequals(std::string_view a, std::string_view b);

enum class CellKind { Number, Missing, Invalid };

// Parses one coordinate cell. Padding is ignored; an empty cell or any case of
// "NaN" is Missing; anything else that is not a finite number is Invalid.
CellKind parse_cell(std::string_view cell, double* value);

// Strict number parse of a trimmed cell (no NaN, no inf); false if not a number.
bool parse_number(std::string_view cell, double* value);

// "line 7, column 12: 'abc' is not a number" (line and column 1-based).
std::string cell_error(std::size_t line, std::size_t column, std::string_view cell,
                       std::string_view problem = "is not a number");

// Tallies how coordinate cells are written so filled values can match them.
class DecimalStats {
 public:
  void add(std::string_view number_text);  // a cell that parsed as a number
  // Most common number of decimals (mantissa decimals for e-notation).
  int decimals() const;
  bool exponent() const { return exponent_cells_ > fixed_cells_; }
  char exponent_char() const { return upper_e_ >= lower_e_ ? 'E' : 'e'; }

 private:
  std::size_t counts_[32] = {};
  std::size_t fixed_cells_ = 0, exponent_cells_ = 0, upper_e_ = 0, lower_e_ = 0;
};

// Fixed or exponent formatting with `decimals` digits after the point.
std::string format_fixed(double value, int decimals);
std::string format_exponent(double value, int decimals, char exponent_char);

// Shortest text that parses back to exactly `value` (for frame numbers and
// times that have no original text).
std::string format_shortest(double value);

bool same_bits(double a, double b);

}  // namespace gapless::text
