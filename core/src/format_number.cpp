#include "format_number.h"

#include <fast_float/fast_float.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace gapless {

namespace {

using u128 = unsigned __int128;

// 5^0..5^27 (the largest below 2^63) and 10^0..10^18.
constexpr int kMaxPow5 = 27;
struct Powers {
  std::uint64_t five[kMaxPow5 + 1] = {};
  std::uint64_t ten[19] = {};
};
constexpr Powers make_powers() {
  Powers p;
  p.five[0] = p.ten[0] = 1;
  for (int i = 1; i <= kMaxPow5; ++i) p.five[i] = p.five[i - 1] * 5;
  for (int i = 1; i < 19; ++i) p.ten[i] = p.ten[i - 1] * 10;
  return p;
}
constexpr Powers kPowers = make_powers();
constexpr const std::uint64_t* kPow5 = kPowers.five;
constexpr const std::uint64_t* kPow10 = kPowers.ten;

// |value| = m * 2^q exactly (value finite).
void decompose(double value, std::uint64_t* m, int* q) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  const int biased = static_cast<int>((bits >> 52) & 0x7FF);
  const std::uint64_t fraction = bits & ((1ull << 52) - 1);
  if (biased == 0) {
    *m = fraction;
    *q = -1074;
  } else {
    *m = fraction | (1ull << 52);
    *q = biased - 1075;
  }
}

int bit_length(u128 x) {
  const auto high = static_cast<std::uint64_t>(x >> 64);
  if (high != 0) return 128 - __builtin_clzll(high);
  const auto low = static_cast<std::uint64_t>(x);
  return low == 0 ? 0 : 64 - __builtin_clzll(low);
}

void put(std::string& out, const char* begin, const char* end) {
  out.append(begin, static_cast<std::size_t>(end - begin));
}

// Writes the decimal digits of k ending just before `end`, at least
// `min_digits` of them (leading zeros); returns where they begin.
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

char* write_digits(char* end, std::uint64_t k, int min_digits) {
  char* p = end;
  while (k >= 100) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * (k % 100), 2);
    k /= 100;
  }
  if (k >= 10) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * k, 2);
  } else {
    *--p = static_cast<char>('0' + k);
  }
  while (end - p < min_digits) *--p = '0';
  return p;
}

// printf's exponent: a sign and at least two digits.
void append_exponent_digits(std::string& out, int exponent) {
  out += exponent < 0 ? '-' : '+';
  char buffer[8];
  char* end = buffer + sizeof buffer;
  const char* begin =
      write_digits(end, static_cast<std::uint64_t>(exponent < 0 ? -exponent : exponent), 2);
  put(out, begin, end);
}

bool same_bits(double a, double b) {
  std::uint64_t x, y;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// Text this file wrote (a finite decimal) read back: fast_float is correctly
// rounded, as strtod.
double read_back(const std::string& s) {
  double v = 0;
  fast_float::from_chars(s.data(), s.data() + s.size(), v);
  return v;
}

}  // namespace

bool parse_decimal(std::string_view text, double* out) {
  std::size_t b = 0, e = text.size();
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (b < e && blank(text[b])) ++b;
  while (e > b && blank(text[e - 1])) --e;
  if (b < e && text[b] == '+') {  // fast_float takes '-' only
    ++b;
    if (b < e && text[b] == '-') return false;
  }
  if (b == e) return false;
  double v = 0;
  const auto r = fast_float::from_chars(text.data() + b, text.data() + e, v);
  if (r.ec != std::errc() || r.ptr != text.data() + e || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

namespace {

// "%.0f" of an integer below 1e15 (exact in a uint64).
std::string format_integer(double value) {
  char buffer[24];
  char* end = buffer + sizeof buffer;
  char* begin = write_digits(end, static_cast<std::uint64_t>(std::fabs(value)), 1);
  if (std::signbit(value)) *--begin = '-';
  return std::string(begin, end);
}

bool is_short_integer(double value) {
  return std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e15;
}

std::string non_finite(double value) {
  return std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf";
}

// The loop the shortest text was first written with, for values the other
// paths do not cover.
std::string format_shortest_printf(double value) {
  char buffer[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (same_bits(read_back(buffer), value)) break;
  }
  return buffer;
}

void append_printf(std::string& out, const char* format, int decimals, double value) {
  char buffer[400];
  std::snprintf(buffer, sizeof buffer, format, decimals, value);
  out += buffer;
}

}  // namespace

namespace number {

bool append_fixed_portable(std::string& out, double value, int decimals) {
  if (!std::isfinite(value) || decimals < 0 || decimals > kMaxPow5) return false;
  // n = round-half-even(|value| * 10^d) = m * 5^d * 2^(q + d), exactly.
  std::uint64_t m;
  int q;
  decompose(value, &m, &q);
  std::uint64_t n = 0;
  if (m != 0) {
    const u128 a = static_cast<u128>(m) * kPow5[decimals];
    const int shift = q + decimals;
    if (shift >= 0) {
      if (bit_length(a) + shift > 64) return false;
      n = static_cast<std::uint64_t>(a << shift);
    } else if (-shift < 128) {
      const int r = -shift;
      const u128 whole = a >> r;
      if ((whole >> 64) != 0) return false;
      n = static_cast<std::uint64_t>(whole);
      const u128 rest = a - (whole << r);
      const u128 half = static_cast<u128>(1) << (r - 1);
      if (rest > half || (rest == half && (n & 1) != 0)) ++n;
    }  // else |value| * 10^d < 2^116 / 2^128: rounds to 0
  }
  // The digits from the last: the decimals, the point, the integer part.
  char buffer[64];
  char* const end = buffer + sizeof buffer;
  char* p = end;
  int left = decimals;
  for (; left >= 2; left -= 2) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * (n % 100), 2);
    n /= 100;
  }
  if (left == 1) {
    *--p = static_cast<char>('0' + n % 10);
    n /= 10;
  }
  if (decimals > 0) *--p = '.';
  p = write_digits(p, n, 1);
  if (std::signbit(value)) *--p = '-';
  put(out, p, end);
  return true;
}

bool round_significant(double value, int digits, std::uint64_t* significand, int* exponent10) {
  if (!std::isfinite(value) || digits < 1 || digits > 17) return false;
  std::uint64_t m;
  int q;
  decompose(value, &m, &q);
  if (m == 0) {
    *significand = 0;
    *exponent10 = 0;
    return true;
  }
  const int e2 = q + 63 - __builtin_clzll(m);  // floor(log2 |value|)
  // floor(e2 * log10(2)), exact for |e2| < 1650: the decimal exponent is this or one more.
  int x = (e2 * 78913) >> 18;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int s = digits - 1 - x;  // |value| * 10^s has `digits` digits before the point
    if (s > kMaxPow5 || s < -kMaxPow5) return false;
    u128 num = m, den = 1;
    if (s > 0) num *= kPow5[s];
    if (s < 0) den = kPow5[-s];
    const int shift = q + s;
    u128 whole, rest;
    if (shift >= 0) {
      if (bit_length(num) + shift > 126) return false;
      num <<= shift;
      whole = den == 1 ? num : num / den;
      rest = num - whole * den;
    } else {
      const int r = -shift;
      if (bit_length(den) + r > 126) return false;
      if (den == 1) {  // a power of two: shifts, no division
        whole = num >> r;
        rest = num - (whole << r);
        den = static_cast<u128>(1) << r;
      } else {
        den <<= r;
        whole = num / den;
        rest = num - whole * den;
      }
    }
    if (whole < kPow10[digits - 1]) {
      --x;
      continue;
    }
    if (whole >= kPow10[digits]) {
      ++x;
      continue;
    }
    auto n = static_cast<std::uint64_t>(whole);
    const u128 twice = rest << 1;
    if (twice > den || (twice == den && (n & 1) != 0)) ++n;
    if (n == kPow10[digits]) {  // 9.99... rounded up to 10.0...
      n = kPow10[digits - 1];
      ++x;
    }
    *significand = n;
    *exponent10 = x;
    return true;
  }
  return false;
}

bool append_exponent_portable(std::string& out, double value, int decimals, char exponent_char) {
  std::uint64_t n;
  int x;
  if (decimals < 0 || !round_significant(value, decimals + 1, &n, &x)) return false;
  char buffer[24];
  char* end = buffer + sizeof buffer;
  const char* begin = write_digits(end, n, decimals + 1);
  if (std::signbit(value)) out += '-';
  out += *begin;
  if (decimals > 0) {
    out += '.';
    put(out, begin + 1, end);
  }
  out += exponent_char;
  append_exponent_digits(out, x);
  return true;
}

bool append_general_portable(std::string& out, double value, int precision) {
  std::uint64_t n;
  int x;
  if (!round_significant(value, precision, &n, &x)) return false;
  char buffer[24];
  char* end = buffer + sizeof buffer;
  const char* digits = write_digits(end, n, precision);
  // %g drops trailing zeros (and then a bare point).
  const char* last = end;
  while (last - digits > 1 && last[-1] == '0') --last;
  if (std::signbit(value)) out += '-';
  if (x < -4 || x >= precision) {  // style e
    out += digits[0];
    if (last - digits > 1) {
      out += '.';
      put(out, digits + 1, last);
    }
    out += 'e';
    append_exponent_digits(out, x);
  } else if (x >= 0) {  // style f, integer part from the digits
    const char* point = digits + x + 1;
    put(out, digits, point);
    if (last > point) {
      out += '.';
      put(out, point, last);
    }
  } else {  // style f, 0.000ddd
    out += '0';
    if (n != 0) {
      out += '.';
      out.append(static_cast<std::size_t>(-x - 1), '0');
      put(out, digits, last);
    }
  }
  return true;
}

std::string format_shortest_portable(double value) {
  if (is_short_integer(value)) return format_integer(value);
  if (!std::isfinite(value)) return non_finite(value);
  std::string s;
  for (int precision = 1; precision <= 17; ++precision) {
    s.clear();
    if (!append_general_portable(s, value, precision)) return format_shortest_printf(value);
    if (same_bits(read_back(s), value)) break;
  }
  return s;
}

}  // namespace number

#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L

std::string format_shortest(double value) {
  if (is_short_integer(value)) return format_integer(value);
  if (!std::isfinite(value)) return non_finite(value);
  // No precision below the shortest round-trip digits (Ryu's) can read back
  // as `value`, so the search of the original loop (precision 1, 2, ...)
  // starts there; it nearly always ends there too.
  char buffer[64];
  const auto shortest =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific);
  int digits = 0;
  for (const char* p = buffer; p < shortest.ptr && *p != 'e'; ++p) digits += *p >= '0' && *p <= '9';
  for (int precision = digits; precision <= 17; ++precision) {
    const auto r =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, precision);
    std::string s(buffer, r.ptr);
    if (precision == 17 || same_bits(read_back(s), value)) return s;
  }
  return format_shortest_printf(value);
}

void append_fixed(std::string& out, double value, int decimals) {
  if (number::append_fixed_portable(out, value, decimals)) return;
  char buffer[400];
  const auto r =
      std::isfinite(value) && decimals >= 0
          ? std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals)
          : std::to_chars_result{nullptr, std::errc::invalid_argument};
  if (r.ec == std::errc()) {
    put(out, buffer, r.ptr);
  } else {
    append_printf(out, "%.*f", decimals, value);
  }
}

void append_exponent(std::string& out, double value, int decimals, char exponent_char) {
  char buffer[64];
  const auto r = std::isfinite(value) && decimals >= 0
                     ? std::to_chars(buffer, buffer + sizeof buffer, value,
                                     std::chars_format::scientific, decimals)
                     : std::to_chars_result{nullptr, std::errc::invalid_argument};
  if (r.ec != std::errc()) {
    append_printf(out, exponent_char == 'e' ? "%.*e" : "%.*E", decimals, value);
    return;
  }
  if (exponent_char != 'e')
    for (char* p = buffer; p < r.ptr; ++p)
      if (*p == 'e') *p = exponent_char;
  put(out, buffer, r.ptr);
}

#else  // no floating-point to_chars (Emscripten 3.1.6's libc++)

std::string format_shortest(double value) { return number::format_shortest_portable(value); }

void append_fixed(std::string& out, double value, int decimals) {
  if (!number::append_fixed_portable(out, value, decimals))
    append_printf(out, "%.*f", decimals, value);
}

void append_exponent(std::string& out, double value, int decimals, char exponent_char) {
  if (!number::append_exponent_portable(out, value, decimals, exponent_char))
    append_printf(out, exponent_char == 'e' ? "%.*e" : "%.*E", decimals, value);
}

#endif

}  // namespace gapless
