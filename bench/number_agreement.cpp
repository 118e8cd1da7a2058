// The number formatting and parsing of a native build (std::to_chars) and of
// a wasm build (Emscripten 3.1.6's libc++ has no floating-point to_chars: the
// portable formatters of format_number.cpp) give the same text: this prints,
// for 300 000 doubles made from fixed bits (no <random> distribution, whose
// output differs between standard libraries), the shortest text, "%.*f" at 8
// precisions, "%.*e" at 4 and the bits read back from "%.*e" text at 3.
// bench/number-agreement.sh builds it both ways and compares the outputs.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "format_number.h"
#include "text_util.h"
using namespace gapless;
static double from_bits(uint64_t b) {
  double v;
  std::memcpy(&v, &b, 8);
  return v;
}
static uint64_t bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, 8);
  return b;
}
int main() {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 300000; ++i) {
    const uint64_t r = rng();
    double v;
    switch (i % 6) {
      case 0:
        v = from_bits(r);
        if (!std::isfinite(v)) v = 1.5;
        break;
      case 1:
        v = (double)(int64_t)(r % 10000000000ull) / 1e5 - 50000;
        break;  // mm with 5 decimals
      case 2:
        v = (double)(r % 200000) / (double)(50 + r % 1000);
        break;  // frame / rate
      case 3:
        v = std::ldexp(1.0, (int)(r % 2098) - 1074);
        break;  // powers of two
      case 4:
        v = ((double)(int64_t)(r % 2000001) - 1000000 + 0.5) / 1000;
        break;  // ties
      default:
        v = (double)(r >> 11) * 0x1p-53 * 10000 - 5000;
        break;
    }
    std::string line = format_shortest(v);
    for (int d : {0, 1, 3, 5, 6, 9, 12, 17}) {
      line += ' ';
      append_fixed(line, v, d);
    }
    for (int d : {0, 6, 10, 17}) {
      line += ' ';
      append_exponent(line, v, d, d % 2 ? 'e' : 'E');
    }
    char b[64];
    for (int p : {6, 12, 17}) {
      std::snprintf(b, sizeof b, "%.*e", p, v);  // musl and glibc print these exactly alike
      double back = 0;
      const bool ok = text::parse_number(b, &back);
      line += ok ? " " + std::to_string(bits(back)) : " reject";
    }
    std::puts(line.c_str());
  }
}
