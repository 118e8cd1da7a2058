// The readers' number parser and the writers' fixed formatter take fast paths
// (core/text_util.cpp); they must give exactly what strtod and printf give.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "format_number.h"
#include "text_util.h"

namespace gapless {
namespace {

std::string printf_fixed(double v, int d) {
  char b[400];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}

TEST(TextNumbers, FixedFormattingIsExactlyPrintf) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mm(-5000.0, 5000.0);
  std::uniform_int_distribution<int> dec(0, 9);
  for (int i = 0; i < 200000; ++i) {
    const double v = i % 3 == 0 ? mm(rng) : mm(rng) * std::pow(10.0, dec(rng) - 6);
    const int d = dec(rng);
    ASSERT_EQ(text::format_fixed(v, d), printf_fixed(v, d)) << v << " " << d;
  }
  // Ties, signs, zeros, rounding to a longer integer part, and the fallback.
  for (double v : {0.5, 1.5, 2.5, -0.5, 0.125, 0.375, -0.0, 0.0, 9.9999, -0.0004, 999.9995, 1e-300,
                   123456789012.5, 4.6e15, 1e300, -1e20})
    for (int d : {0, 1, 2, 3, 5, 6})
      EXPECT_EQ(text::format_fixed(v, d), printf_fixed(v, d)) << v << " " << d;
}

TEST(TextNumbers, ParsingIsExactlyStrtod) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> mm(-5000.0, 5000.0);
  std::uniform_int_distribution<int> dec(0, 17);
  for (int i = 0; i < 200000; ++i) {
    char b[64];
    if (i % 4 == 0)
      std::snprintf(b, sizeof b, "%.*e", dec(rng), mm(rng));
    else
      std::snprintf(b, sizeof b, "%.*f", dec(rng), mm(rng));
    double got = 0;
    ASSERT_TRUE(text::parse_number(b, &got)) << b;
    ASSERT_TRUE(text::same_bits(got, std::strtod(b, nullptr))) << b;
  }
  for (const char* s : {"0", "-0", "-0.000", ".5", "5.", "1e22", "1e-22", "123456789012345",
                        "1234567890123456", "0.000000000000000000000001", "1E+3", "+2.5",
                        "00012.50", "4.9e-324", "1.7976931348623157e308"}) {
    double got = 0;
    ASSERT_TRUE(text::parse_number(s, &got)) << s;
    EXPECT_TRUE(text::same_bits(got, std::strtod(s, nullptr))) << s;
  }
  for (const char* bad : {"", "-", ".", "e5", "1e", "1e+", "1.2.3", "--1", "1-", "0x10", "inf",
                          "nan", "1,5", "++1", "1e5x", " "}) {
    double got = 0;
    EXPECT_FALSE(text::parse_number(bad, &got)) << bad;
  }
}

// Option values and the core's own texts read back without the C library's
// strtod (parse_decimal): the same doubles as strtod, on blanks and a sign too.
TEST(TextNumbers, ParseDecimalIsStrtodOnDecimalText) {
  for (const char* s : {"200", " 200 ", "+5", "-5", "0.02", "1e-3", "2.5E+2", "0.5\n", "99.95"}) {
    double got = 0;
    ASSERT_TRUE(parse_decimal(s, &got)) << s;
    EXPECT_TRUE(text::same_bits(got, std::strtod(s, nullptr))) << s;
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> any(-1e6, 1e6);
  for (int i = 0; i < 20000; ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", any(rng));
    double got = 0;
    ASSERT_TRUE(parse_decimal(b, &got)) << b;
    ASSERT_TRUE(text::same_bits(got, std::strtod(b, nullptr))) << b;
  }
  for (const char* bad : {"", " ", "+", "+-5", "--5", "0x10", "inf", "nan", "1e400", "5abc", "1 2"}) {
    double got = 0;
    EXPECT_FALSE(parse_decimal(bad, &got)) << bad;
  }
}

}  // namespace
}  // namespace gapless
