// A frozen copy of the number parsing and formatting of commit e7f06f1 (before
// the text speed work): the reference the new code must equal, bit for bit and
// byte for byte (test_text_equality.cpp). Native only (std::from_chars). Do not
// change it: it is the definition of "today's results".
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace gapless::legacy {

namespace {

constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool parse_fast(std::string_view s, double* value) {
  std::size_t i = 0;
  const bool negative = s[0] == '-';
  if (negative) ++i;
  std::uint64_t mantissa = 0;
  int digits = 0, exponent = 0;
  bool any = false;
  for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
    any = true;
    if (mantissa == 0 && s[i] == '0') continue;  // leading zeros are not significant
    if (++digits > 15) return false;
    mantissa = mantissa * 10 + static_cast<unsigned>(s[i] - '0');
  }
  if (i < s.size() && s[i] == '.') {
    for (++i; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
      any = true;
      --exponent;
      if (mantissa == 0 && s[i] == '0') continue;
      if (++digits > 15) return false;
      mantissa = mantissa * 10 + static_cast<unsigned>(s[i] - '0');
    }
  }
  if (!any) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    if (i == s.size()) return false;
    int e = 0;
    for (; i < s.size() && s[i] >= '0' && s[i] <= '9'; ++i) {
      if (e > 1000) return false;
      e = e * 10 + (s[i] - '0');
    }
    exponent += eneg ? -e : e;
  }
  if (i != s.size()) return false;
  double v = static_cast<double>(mantissa);  // exact: < 10^15 < 2^53
  if (mantissa != 0) {
    if (exponent < -22 || exponent > 22) return false;
    v = exponent < 0 ? v / kPow10[-exponent] : v * kPow10[exponent];
  }
  *value = negative ? -v : v;
  return true;
}

}  // namespace

inline bool parse_number(std::string_view s, double* value) {
  if (s.empty()) return false;
  if (s.front() != '+' && parse_fast(s, value)) return true;
  // from_chars rejects a leading '+', which some exporters write.
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *value);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*value);
}

inline std::string format_fixed(double value, int decimals) {
  // Exactly what printf("%.*f") writes (the decimal expansion of the double,
  // rounded half to even), without printf where the integer arithmetic
  // suffices: |value| * 10^decimals < 2^52. n is the integer part of
  // value * 10^d, settled with fma, whose single rounding never changes the
  // sign of value * 10^d - k: so every comparison below is exact.
  // (Emscripten's printf formats in software long double: 10x slower.)
  if (std::isfinite(value) && decimals >= 0 && decimals <= 22) {
    const double p = kPow10[decimals];
    const double a = std::fabs(value);
    if (a * p < 4503599627370496.0) {  // 2^52
      double n = std::floor(a * p);
      while (std::fma(a, p, -(n + 1)) >= 0) n += 1;
      while (n > 0 && std::fma(a, p, -n) < 0) n -= 1;
      const double half = std::fma(a, p, -(n + 0.5));
      if (half > 0 || (half == 0 && std::fmod(n, 2.0) != 0)) n += 1;
      char digits[32];
      int len = 0;
      auto k = static_cast<std::uint64_t>(n);
      do {
        digits[len++] = static_cast<char>('0' + k % 10);
        k /= 10;
      } while (k > 0);
      while (len <= decimals) digits[len++] = '0';  // at least one digit before the point
      std::string out;
      out.reserve(static_cast<std::size_t>(len) + 2);
      if (std::signbit(value)) out += '-';
      for (int i = len - 1; i >= 0; --i) {
        out += digits[i];
        if (i == decimals && decimals > 0) out += '.';
      }
      return out;
    }
  }
  char buffer[400];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

inline std::string format_exponent(double value, int decimals, char exponent_char) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, exponent_char == 'e' ? "%.*e" : "%.*E", decimals, value);
  return buffer;
}

inline std::string format_shortest(double value) {
  char buffer[64];
  // Frame numbers are integers; %g would turn 100 into "1e+02".
  if (std::isfinite(value) && value == std::floor(value) && std::fabs(value) < 1e15) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
    return buffer;
  }
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf";
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    const double back = std::strtod(buffer, nullptr);
    std::uint64_t x, y;
    std::memcpy(&x, &back, sizeof x);
    std::memcpy(&y, &value, sizeof y);
    if (x == y) break;
  }
  return buffer;
}

}  // namespace gapless::legacy
