// Text helpers shared by the TRC and CSV readers and writers: line and cell
// splitting over string_views (no copies, no iostreams), number parsing that
// accepts what lab files contain, and number formatting for filled samples.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "format_number.h"

#include "../cold.h"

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

// Parses one coordinate cell. Padding is ignored; an empty cell or a NaN in
// any spelling (see is_nan_text) is Missing; anything else that is not a
// finite number is Invalid (coordinate_error says why).
CellKind parse_cell(std::string_view cell, double* value);

// A NaN as C libraries print it, in any case, with an optional sign: "NaN",
// "nan(ind)" (glibc, MSVC), "-nan(snan)", and MSVC's old "-1.#IND",
// "1.#QNAN", "1.#SNAN" with trailing digits ("-1.#IND00", "1.#QNAN0").
// Lab software exported from Windows writes these for an unmeasured marker.
bool is_nan_text(std::string_view trimmed);

// An infinity as C libraries print it: "inf", "-Infinity", "1.#INF00".
bool is_infinity_text(std::string_view trimmed);

// Strict number parse of a trimmed cell (no NaN, no inf); false if not a number.
// Accepts what std::from_chars accepts (a decimal, optionally in e-notation),
// plus one leading '+', and refuses a result that overflows or underflows to
// zero, as libstdc++'s from_chars does. The value is correctly rounded.
bool parse_number(std::string_view cell, double* value);

inline constexpr double kExactPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                         1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                         1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
inline constexpr std::uint64_t kPowers10[] = {1,      10,      100,      1000,     10000,
                                              100000, 1000000, 10000000, 100000000};

namespace detail {

// The number of leading bytes of `word` (8 characters, the first in the low
// byte) that are ASCII digits.
inline int leading_digits(std::uint64_t word) {
  // A byte is a digit when its high nibble is 3 and adding 6 keeps it so.
  const std::uint64_t not_digit =
      ((word & 0xF0F0F0F0F0F0F0F0ull) ^ 0x3030303030303030ull) |
      (((word + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull) ^ 0x3030303030303030ull);
  return not_digit == 0 ? 8 : __builtin_ctzll(not_digit) / 8;
}

// The value of the first n (1..8) digits of `word`.
inline std::uint64_t digits_value(std::uint64_t word, int n) {
  // Right-align the n digits as the last of eight, the others '0'.
  word = n == 8 ? word : (word << (8 * (8 - n))) | (0x3030303030303030ull >> (8 * n));
  word -= 0x3030303030303030ull;
  word = (word * 10 + (word >> 8)) & 0x00FF00FF00FF00FFull;
  word = (word * 100 + (word >> 16)) & 0x0000FFFF0000FFFFull;
  return (word * 10000 + (word >> 32)) & 0xFFFFFFFFull;
}

}  // namespace detail

// The number cells of lab files, fast, for the row loops: reads
// -?d*(.d*)?([eE][+-]?d+)? (at least one digit, at most 19 in all, leading
// zeros included) from `p` and returns where it stops, with *value, when
// Clinger's fast path gives the double exactly: a significand of at most
// 2^53 times or divided by a power of ten up to 10^22, one IEEE operation,
// so correctly rounded (the same bits as parse_number). *decimals is the
// digits after the point, *exponent_char the 'e' or 'E' (0 without). Returns
// nullptr where it does not apply; the caller then takes parse_cell's
// general path on the whole cell.
inline const char* scan_plain_number(const char* p, const char* end, double* value, int* decimals,
                                     char* exponent_char) {
  const char* s = p;
  const bool negative = s != end && *s == '-';
  if (negative) ++s;
  std::uint64_t significand = 0;
  const char* const int_begin = s;
  for (; s != end && static_cast<unsigned char>(*s - '0') < 10; ++s)
    significand = significand * 10 + static_cast<unsigned char>(*s - '0');
  int digits = static_cast<int>(s - int_begin);  // leading zeros included
  int fraction = 0;
  if (s != end && *s == '.') {
    const char* const frac_begin = ++s;
    // Eight characters at a time where the line has them (most fractions
    // are 3 to 8 digits), then one by one.
    while (end - s >= 8) {
      std::uint64_t word;
      std::memcpy(&word, s, 8);
      const int n = detail::leading_digits(word);
      if (n == 0) break;
      significand = significand * kPowers10[n] + detail::digits_value(word, n);
      s += n;
      if (n < 8) break;
    }
    for (; s != end && static_cast<unsigned char>(*s - '0') < 10; ++s)
      significand = significand * 10 + static_cast<unsigned char>(*s - '0');
    fraction = static_cast<int>(s - frac_begin);
    digits += fraction;
  }
  // At most 19 digits: the significand has not wrapped around.
  if (digits == 0 || digits > 19) return nullptr;
  int exponent = -fraction;
  char e_char = 0;
  if (s != end && (*s == 'e' || *s == 'E')) {
    e_char = *s;
    const char* t = s + 1;
    bool e_negative = false;
    if (t != end && (*t == '+' || *t == '-')) e_negative = *t++ == '-';
    if (t == end || static_cast<unsigned char>(*t - '0') >= 10) return nullptr;
    int e = 0;
    for (; t != end && static_cast<unsigned char>(*t - '0') < 10; ++t) {
      if (e > 100000) return nullptr;
      e = e * 10 + (*t - '0');
    }
    exponent += e_negative ? -e : e;
    s = t;
  }
  double v = 0;
  if (significand != 0) {
    if (significand > (1ull << 53) || exponent < -22 || exponent > 22) return nullptr;
    v = static_cast<double>(significand);  // exact
    v = exponent < 0 ? v / kExactPow10[-exponent] : v * kExactPow10[exponent];
  }
  *value = negative ? -v : v;
  *decimals = fraction;
  *exponent_char = e_char;
  return s;
}

// "line 7, column 12: 'abc' is not a number" (line and column 1-based). The
// cell is shown through quote().
std::string cell_error(std::size_t line, std::size_t column, std::string_view cell,
                       std::string_view problem = "is not a number");

// cell_error for a coordinate cell that parse_cell found Invalid: an
// infinity is named as such (a file can hold one; it is not a typo).
std::string coordinate_error(std::size_t line, std::size_t column, std::string_view cell);

// File content made safe to show in a message: at most `max_chars`
// characters, "..." when cut; control bytes and bytes that are not UTF-8 are
// written \xNN, so a binary file cannot put raw bytes on a terminal.
std::string quote(std::string_view s, std::size_t max_chars = 20);

// Tallies how coordinate cells are written so filled values can match them.
class DecimalStats {
 public:
  void add(std::string_view number_text);  // a cell that parsed as a number
  // The same for a cell scan_plain_number read: `decimals` after the point,
  // `exponent_char` 'e', 'E' or 0.
  void add_plain(int decimals, char exponent_char) {
    ++counts_[decimals > 31 ? 31 : decimals];
    if (exponent_char == 0) {
      ++fixed_cells_;
    } else {
      ++exponent_cells_;
      ++(exponent_char == 'E' ? upper_e_ : lower_e_);
    }
  }
  // Most common number of decimals (mantissa decimals for e-notation).
  int decimals() const;
  bool exponent() const { return exponent_cells_ > fixed_cells_; }
  char exponent_char() const { return upper_e_ >= lower_e_ ? 'E' : 'e'; }

 private:
  std::size_t counts_[32] = {};
  std::size_t fixed_cells_ = 0, exponent_cells_ = 0, upper_e_ = 0, lower_e_ = 0;
};

// Fixed or exponent formatting with `decimals` digits after the point: what
// printf's "%.*f" and "%.*e" (or "%.*E") write (format_number.h).
std::string format_fixed(double value, int decimals);
std::string format_exponent(double value, int decimals, char exponent_char);
using gapless::append_exponent;  // format_number.h
using gapless::append_fixed;

// Shortest text that parses back to exactly `value` (for frame numbers and
// times that have no original text).
using gapless::format_shortest;  // format_number.h

bool same_bits(double a, double b);

}  // namespace gapless::text
