#include "text_util.h"

#include <fast_float/fast_float.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace gapless::text {

Lines split_lines(std::string_view text) {
  Lines result;
  // Files from old Mac tools end lines with a bare CR; everything else uses LF
  // or CRLF. The first line ending decides what the writer will use.
  const std::size_t first_lf = text.find('\n');
  const bool bare_cr = first_lf == std::string_view::npos && text.find('\r') != text.npos;
  const char eol = bare_cr ? '\r' : '\n';
  if (bare_cr) {
    result.line_ending = "\r";
  } else if (first_lf != text.npos && first_lf > 0 && text[first_lf - 1] == '\r') {
    result.line_ending = "\r\n";
  }
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(eol, start);
    const bool last = end == text.npos;
    if (last) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!bare_cr && !line.empty() && line.back() == '\r') line.remove_suffix(1);
    result.lines.push_back(line);
    start = last ? text.size() : end + 1;
  }
  result.final_newline = !text.empty() && text.back() == eol;
  return result;
}

static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v'; }

std::size_t used_cells(std::string_view line, char delimiter) {
  std::size_t end = line.size();
  while (end > 0 && (line[end - 1] == delimiter || is_space(line[end - 1]))) --end;
  if (end == 0) return 0;
  std::size_t cells = 1;
  for (std::size_t i = 0; i < end; ++i) cells += line[i] == delimiter ? 1 : 0;
  return cells;
}

void split_cells(std::string_view line, char delimiter, std::vector<std::string_view>& out) {
  out.clear();
  // A plain loop: cells are short, so a memchr call per cell costs more.
  const char* data = line.data();
  const std::size_t n = line.size();
  std::size_t start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (data[i] == delimiter) {
      out.emplace_back(data + start, i - start);
      start = i + 1;
    }
  }
  out.emplace_back(data + start, n - start);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool is_blank(std::string_view line, char delimiter) {
  for (char c : line)
    if (c != delimiter && !is_space(c)) return false;
  return true;
}

static char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

bool only_whitespace(std::string_view s) {
  for (char c : s)
    if (!is_space(c) && c != '\n' && c != '\f') return false;
  return true;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

namespace {

// A digit 1-9 before the exponent: the text names a number that is not zero.
bool nonzero_significand(const char* p, const char* end) {
  for (; p != end && *p != 'e' && *p != 'E'; ++p)
    if (*p >= '1' && *p <= '9') return true;
  return false;
}

}  // namespace

bool parse_number(std::string_view s, double* value) {
  if (s.empty()) return false;
  // from_chars rejects a leading '+', which some exporters write.
  if (s.front() == '+') {
    s.remove_prefix(1);
    if (s.empty() || s.front() == '+') return false;
  }
  const char* const begin = s.data();
  const char* const end = begin + s.size();
  int decimals = 0;
  char exponent_char = 0;
  if (scan_plain_number(begin, end, value, &decimals, &exponent_char) == end) return true;
  // The general case (more digits, large exponents), correctly rounded by
  // fast_float, the algorithm of libstdc++'s from_chars; the same in wasm,
  // where libc++ has no floating-point from_chars. libstdc++ also reports a
  // result that overflows, or underflows to zero, as out of range.
  double v = 0;
  const auto r = fast_float::from_chars(begin, end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return false;
  if (v == 0 && nonzero_significand(begin, end)) return false;
  *value = v;
  return true;
}

CellKind parse_cell(std::string_view cell, double* value) {
  int decimals = 0;
  char exponent_char = 0;
  const char* end = cell.data() + cell.size();
  if (!cell.empty() && scan_plain_number(cell.data(), end, value, &decimals, &exponent_char) == end)
    return CellKind::Number;
  cell = trim(cell);
  if (cell.empty()) {
    *value = std::nan("");
    return CellKind::Missing;
  }
  // Numbers first: they are nearly every cell, and no NaN spelling parses.
  if (parse_number(cell, value)) return CellKind::Number;
  if (is_nan_text(cell)) {
    *value = std::nan("");
    return CellKind::Missing;
  }
  return CellKind::Invalid;
}

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Strips one leading sign.
std::string_view unsigned_part(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  return s;
}

// MSVC's "1.#INF00": digits, '.', '#', then `word`, then optional digits.
bool msvc_special(std::string_view s, std::string_view word) {
  std::size_t i = 0;
  while (i < s.size() && is_digit(s[i])) ++i;
  if (i == 0 || s.substr(i, 2) != ".#") return false;
  i += 2;
  if (!iequals(s.substr(i, word.size()), word)) return false;
  for (i += word.size(); i < s.size(); ++i)
    if (!is_digit(s[i])) return false;
  return true;
}

}  // namespace

bool is_nan_text(std::string_view s) {
  s = unsigned_part(s);
  if (iequals(s, "nan")) return true;
  if (s.size() > 4 && iequals(s.substr(0, 4), "nan(") && s.back() == ')') {
    // C99's nan(n-char-sequence): letters, digits and '_'.
    for (char c : s.substr(4, s.size() - 5))
      if (!(is_digit(c) || c == '_' || (lower(c) >= 'a' && lower(c) <= 'z'))) return false;
    return true;
  }
  return msvc_special(s, "IND") || msvc_special(s, "QNAN") || msvc_special(s, "SNAN");
}

bool is_infinity_text(std::string_view s) {
  s = unsigned_part(s);
  return iequals(s, "inf") || iequals(s, "infinity") || msvc_special(s, "INF");
}

std::string quote(std::string_view s, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0, i = 0;
  for (; i < s.size() && shown < max_chars; ++shown) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // A whole UTF-8 sequence (a name like "Épaule") is one character.
    std::size_t length = c >= 0xC2 && c <= 0xDF   ? 2
                         : c >= 0xE0 && c <= 0xEF ? 3
                         : c >= 0xF0 && c <= 0xF4 ? 4
                                                  : 0;
    for (std::size_t k = 1; k < length; ++k)
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) length = 0;
    if (length > 0) {
      out.append(s.substr(i, length));
      i += length;
      continue;
    }
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02X", c);
    out += hex;
    ++i;
  }
  if (i < s.size()) out += "...";
  return out;
}

std::string cell_error(std::size_t line, std::size_t column, std::string_view cell,
                       std::string_view problem) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column) + ": '" +
         quote(cell) + "' " + std::string(problem);
}

namespace {

// A number by its spelling ([+-] digits [. digits] [e [+-] digits]), which
// did not parse: it leaves the range of a double (1e-400, 1e400, 400 digits).
bool number_spelling(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++digits;
  }
  if (!digits) return false;
  if (i == s.size()) return true;
  if (s[i] != 'e' && s[i] != 'E') return false;
  ++i;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t exponent = i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
  return i == s.size() && i > exponent;
}

}  // namespace

GAPLESS_COLD std::string coordinate_error(std::size_t line, std::size_t column,
                                          std::string_view cell) {
  if (is_infinity_text(trim(cell)))
    return cell_error(line, column, trim(cell),
                      "is infinite; a marker coordinate must be a finite number or a missing "
                      "value");
  if (number_spelling(trim(cell)))
    return cell_error(line, column, trim(cell),
                      "is out of the range of a double (too large or too small for any "
                      "coordinate)");
  return cell_error(line, column, cell);
}

void DecimalStats::add(std::string_view s) {
  // One pass by hand: find_first_of calls memchr per character, which showed
  // up as a sixth of the read time.
  s = trim(s);
  std::size_t dot = s.size(), e = s.size();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '.') {
      dot = i;
    } else if (s[i] == 'e' || s[i] == 'E') {
      e = i;
      break;
    }
  }
  std::size_t decimals = dot < e ? e - dot - 1 : 0;
  if (decimals > 31) decimals = 31;
  ++counts_[decimals];
  if (e == s.size()) {
    ++fixed_cells_;
  } else {
    ++exponent_cells_;
    ++(s[e] == 'E' ? upper_e_ : lower_e_);
  }
}

int DecimalStats::decimals() const {
  int best = 5;  // nothing seen: a common TRC choice
  std::size_t best_count = 0;
  for (int d = 0; d < 32; ++d) {
    if (counts_[d] > best_count) {
      best = d;
      best_count = counts_[d];
    }
  }
  return best;
}

std::string format_fixed(double value, int decimals) {
  std::string out;
  append_fixed(out, value, decimals);
  return out;
}

std::string format_exponent(double value, int decimals, char exponent_char) {
  std::string out;
  append_exponent(out, value, decimals, exponent_char);
  return out;
}

bool same_bits(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

}  // namespace gapless::text
