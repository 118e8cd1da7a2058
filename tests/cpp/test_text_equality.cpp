// The fast number parsing and formatting (text_util.cpp, format_number.cpp)
// against the code they replaced (legacy_text_numbers.h, a frozen copy of
// commit e7f06f1) and against glibc's printf: the same acceptance and the same
// bits read, the same bytes written. The portable formatters (what the wasm
// build uses, having no floating-point to_chars) are checked against the
// native ones here too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "legacy_text_numbers.h"
#include "text_util.h"

namespace gapless {
namespace {

std::string printf_string(const char* format, int precision, double v) {
  char b[512];
  std::snprintf(b, sizeof b, format, precision, v);
  return b;
}

double from_bits(std::uint64_t bits) {
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// Doubles of every kind the writers meet, and the corners: marker
// coordinates at every scale, exact ties, integers, powers of two (where the
// round-trip interval is lopsided), subnormals, the extremes, random bits.
class Values {
 public:
  explicit Values(std::uint64_t seed) : rng_(seed) {}
  double next() {
    std::uniform_int_distribution<int> kind(0, 9);
    std::uniform_real_distribution<double> mm(-5000.0, 5000.0);
    std::uniform_int_distribution<int> scale(-30, 30);
    switch (kind(rng_)) {
      case 0:
      case 1:
        return mm(rng_);
      case 2:
        return mm(rng_) * std::pow(10.0, scale(rng_));
      case 3: {  // a decimal with few digits, exactly halfway at some precision
        std::uniform_int_distribution<int> n(-2000000, 2000000);
        return (n(rng_) + 0.5) / std::pow(10.0, std::uniform_int_distribution<int>(0, 6)(rng_));
      }
      case 4:
        return std::ldexp(1.0, std::uniform_int_distribution<int>(-1074, 1023)(rng_)) *
               (rng_() % 2 ? 1 : -1);
      case 5:
        return static_cast<double>(
            static_cast<std::int64_t>(rng_() >> std::uniform_int_distribution<int>(10, 63)(rng_)));
      case 6: {  // frame / rate, as times are
        const int rates[] = {50, 60, 100, 120, 150, 200, 240, 250, 500, 1000, 30, 360};
        return std::uniform_int_distribution<int>(0, 200000)(rng_) /
               static_cast<double>(rates[rng_() % 12]);
      }
      case 7: {
        double v;
        do v = from_bits(rng_());
        while (!std::isfinite(v));
        return v;
      }
      case 8:  // subnormals and the extremes
        return from_bits(rng_() % 0x0010000000000000ull) * (rng_() % 2 ? 1 : -1);
      default: {  // the next and previous double of a short decimal
        double v = std::round(mm(rng_) * 1000) / 1000;
        return std::nextafter(v, rng_() % 2 ? 1e300 : -1e300);
      }
    }
  }
  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

const double kCorners[] = {0.0,
                           -0.0,
                           0.5,
                           1.5,
                           2.5,
                           -0.5,
                           0.125,
                           0.375,
                           9.9999,
                           -0.0004,
                           999.9995,
                           0.05,
                           0.15,
                           1e-300,
                           123456789012.5,
                           4.6e15,
                           1e15,
                           999999999999999.0,
                           1e300,
                           -1e20,
                           5e-324,
                           2.2250738585072014e-308,
                           1.7976931348623157e308,
                           9007199254740992.0,
                           9007199254740993.0,
                           1.0 / 3,
                           2.0 / 3,
                           0.1,
                           0.2,
                           0.3,
                           1e21,
                           1e22,
                           1e23,
                           5e-5,
                           0.0001,
                           0.00001,
                           123456.5,
                           1234567.5,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           -std::numeric_limits<double>::quiet_NaN()};

TEST(TextEquality, FixedIsPrintfAndTheOldCode) {
  Values values(1);
  auto check = [](double v, int d) {
    const std::string want = printf_string("%.*f", d, v);
    ASSERT_EQ(text::format_fixed(v, d), want) << v << " " << d;
    ASSERT_EQ(legacy::format_fixed(v, d), want) << v << " " << d;
    std::string portable;
    const bool covered = number::append_fixed_portable(portable, v, d);
    if (covered) ASSERT_EQ(portable, want) << v << " " << d;
    // Marker coordinates never leave the exact integer path (wasm's fallback
    // is printf): it covers every |v| * 10^d below 10^19.
    if (d <= 27 && std::fabs(v) * std::pow(10.0, d) < 1e19) ASSERT_TRUE(covered) << v << " " << d;
  };
  for (int i = 0; i < 300000; ++i) check(values.next(), static_cast<int>(values.rng()() % 18));
  for (double v : kCorners)
    for (int d = 0; d <= 31; ++d) check(v, d);
  // The writers' precisions (3 to 17 decimals) on values with that many.
  for (int i = 0; i < 100000; ++i) {
    const int d = 3 + static_cast<int>(values.rng()() % 15);
    const double v = std::round(values.next() * std::pow(10.0, d % 8)) / std::pow(10.0, d % 8);
    check(v, d);
  }
}

TEST(TextEquality, ExponentIsPrintfAndTheOldCode) {
  Values values(2);
  auto check = [](double v, int d, char e) {
    const std::string want = printf_string(e == 'e' ? "%.*e" : "%.*E", d, v);
    ASSERT_EQ(text::format_exponent(v, d, e), want) << v << " " << d;
    ASSERT_EQ(legacy::format_exponent(v, d, e), want) << v << " " << d;
    std::string portable;
    if (number::append_exponent_portable(portable, v, d, e))
      ASSERT_EQ(portable, want) << v << " " << d;
  };
  for (int i = 0; i < 300000; ++i)
    check(values.next(), static_cast<int>(values.rng()() % 18), i % 2 ? 'e' : 'E');
  for (double v : kCorners)
    for (int d = 0; d <= 17; ++d) check(v, d, d % 2 ? 'e' : 'E');
}

TEST(TextEquality, GeneralIsPrintf) {
  Values values(3);
  std::size_t portable_used = 0, total = 0;
  auto check = [&](double v, int p) {
    std::string portable;
    ++total;
    if (!number::append_general_portable(portable, v, p)) return;
    ++portable_used;
    ASSERT_EQ(portable, printf_string("%.*g", p, v)) << v << " " << p;
  };
  for (int i = 0; i < 300000; ++i) check(values.next(), 1 + static_cast<int>(values.rng()() % 17));
  for (double v : kCorners)
    for (int p = 1; p <= 17; ++p) check(v, p);
  // The portable code must cover what files hold, not only fall back.
  EXPECT_GT(portable_used, total * 7 / 10);
}

TEST(TextEquality, ShortestIsTheOldCode) {
  Values values(4);
  std::size_t n = 0;
  auto check = [&](double v) {
    const std::string want = legacy::format_shortest(v);
    ASSERT_EQ(format_shortest(v), want) << v;
    ASSERT_EQ(number::format_shortest_portable(v), want) << v;
    ++n;
  };
  for (int i = 0; i < 60000; ++i) check(values.next());
  for (double v : kCorners) check(v);
  // Every power of two (lopsided round-trip intervals) and its neighbours.
  for (int e = -1074; e <= 1023; ++e) {
    const double v = std::ldexp(1.0, e);
    check(v);
    check(std::nextafter(v, 0.0));
    check(std::nextafter(v, 1e308));
  }
  EXPECT_GT(n, 60000u);
}

// Strings of the shapes cells take, and of the shapes they should not.
class Cells {
 public:
  explicit Cells(std::uint64_t seed) : rng_(seed) {}
  std::string next() {
    const int kind = pick(20);
    if (kind == 0) return specials_[pick(sizeof specials_ / sizeof *specials_)];
    if (kind == 1) {
      char b[64];
      const double v = values_.next();
      const int p = pick(18);
      const char* f[] = {"%.*f", "%.*e", "%.*E", "%.*g", "%+.*f", "%+.*e", "%.*a"};
      std::snprintf(b, sizeof b, f[pick(7)], p, v);
      return b;
    }
    std::string s;
    s += pads_[pick(8)];
    const char* signs[] = {"", "", "", "-", "-", "+", "++", "+-", "-+", "--"};
    s += signs[pick(10)];
    digits(s, pick(4) == 0 ? pick(30) : pick(8));
    if (pick(3) != 0) {
      s += '.';
      digits(s, pick(4) == 0 ? pick(30) : pick(8));
    }
    if (pick(4) == 0) {
      s += pick(2) ? 'e' : 'E';
      const char* esigns[] = {"", "+", "-", "--", "+-"};
      s += esigns[pick(5)];
      const int e = pick(5) == 0 ? pick(100000) : pick(3) == 0 ? 280 + pick(60) : pick(30);
      if (pick(20) != 0) s += std::to_string(e);
    }
    const char* tails[] = {"", "", "", "", " ", "\t", "\r", "x", ",", ".", "e", "5", "\v", "\n"};
    s += tails[pick(14)];
    return s;
  }

 private:
  int pick(std::size_t n) { return static_cast<int>(rng_() % n); }
  void digits(std::string& s, int n) {
    const bool zeros = pick(4) == 0;  // runs of zeros: leading, trailing, underflow
    for (int i = 0; i < n; ++i)
      s += zeros && pick(5) != 0 ? '0' : static_cast<char>('0' + pick(10));
  }
  std::mt19937_64 rng_;
  Values values_{99};
  const char* pads_[8] = {"", "", "", "", " ", "  ", "\t", " \t"};
  const char* specials_[40] = {"",
                               " ",
                               "nan",
                               "NaN",
                               "-nan",
                               "+nan",
                               "nan(ind)",
                               "-1.#IND",
                               "1.#QNAN",
                               "1.#INF00",
                               "inf",
                               "-inf",
                               "+inf",
                               "infinity",
                               "-Infinity",
                               "0x1p3",
                               "0x10",
                               "1e-400",
                               "-1e-400",
                               "0e-400",
                               "1e400",
                               "2e-324",
                               "3e-324",
                               "2.4703282292062327e-324",
                               "2.4703282292062328e-324",
                               "4.9406564584124654e-324",
                               "1.7976931348623157e308",
                               "1.7976931348623158e308",
                               "1.7976931348623159e308",
                               "9007199254740992",
                               "9007199254740993",
                               "9007199254740993.0",
                               "18446744073709551615",
                               "18446744073709551616",
                               "1234567890123456789",
                               "12345678901234567890",
                               "0.000000000000000000000000000001e-290",
                               ".",
                               "-",
                               "e5"};
};

bool legacy_parse_cell(std::string_view cell, double* v) {
  cell = text::trim(cell);
  if (cell.empty()) return false;
  return legacy::parse_number(cell, v);
}

TEST(TextEquality, ParsingIsTheOldCode) {
  Cells cells(5);
  std::size_t accepted = 0, plain = 0;
  for (int i = 0; i < 2000000; ++i) {
    const std::string s = cells.next();
    double want = -7, got = -7;
    const bool a = legacy::parse_number(s, &want);
    const bool b = text::parse_number(s, &got);
    ASSERT_EQ(a, b) << "'" << s << "'";
    if (a) {
      ASSERT_TRUE(text::same_bits(want, got)) << "'" << s << "'";
      ++accepted;
    }
    // parse_cell: trimmed, then a number, or a NaN spelling (missing).
    double cell_want = -7, cell_got = -7;
    const bool number = legacy_parse_cell(s, &cell_want);
    const text::CellKind kind = text::parse_cell(s, &cell_got);
    if (number) {
      ASSERT_EQ(kind, text::CellKind::Number) << "'" << s << "'";
      ASSERT_TRUE(text::same_bits(cell_want, cell_got)) << "'" << s << "'";
    } else {
      const std::string_view t = text::trim(s);
      const text::CellKind want_kind =
          t.empty() || text::is_nan_text(t) ? text::CellKind::Missing : text::CellKind::Invalid;
      ASSERT_EQ(kind, want_kind) << "'" << s << "'";
    }
    // The row loops' fast path, where it applies, gives the same number and
    // the decimals DecimalStats counts.
    int decimals = -1;
    char e = 1;
    double fast = -7;
    const char* end = s.data() + s.size();
    if (text::scan_plain_number(s.data(), end, &fast, &decimals, &e) == end && !s.empty()) {
      ++plain;
      ASSERT_TRUE(a) << "'" << s << "'";
      ASSERT_TRUE(text::same_bits(fast, want)) << "'" << s << "'";
      text::DecimalStats by_text, by_scan;
      by_text.add(s);
      by_scan.add_plain(decimals, e);
      ASSERT_EQ(by_text.decimals(), by_scan.decimals()) << "'" << s << "'";
      ASSERT_EQ(by_text.exponent(), by_scan.exponent()) << "'" << s << "'";
      ASSERT_EQ(by_text.exponent_char(), by_scan.exponent_char()) << "'" << s << "'";
    }
  }
  EXPECT_GT(accepted, 250000u);
  EXPECT_GT(plain, 100000u);
}

// Every double the writers print, read back: exactly the old reader's value.
TEST(TextEquality, ParsingWhatPrintfWrites) {
  Values values(6);
  for (int i = 0; i < 500000; ++i) {
    const double v = values.next();
    const int p = static_cast<int>(values.rng()() % 18);
    const char* formats[] = {"%.*f", "%.*e", "%.*E", "%.*g"};
    const std::string s = printf_string(formats[i % 4], p, v);
    double want = -7, got = -7;
    const bool a = legacy::parse_number(s, &want);
    ASSERT_EQ(a, text::parse_number(s, &got)) << s;
    if (a) {
      ASSERT_TRUE(text::same_bits(want, got)) << s;
      ASSERT_TRUE(text::same_bits(got, std::strtod(s.c_str(), nullptr))) << s;
    }
  }
}

}  // namespace
}  // namespace gapless
