// Numbers as text, exactly as printf writes them, without printf: the
// writers' fixed ("%.*f") and e-notation ("%.*e") cells, and the shortest
// text that reads back as the same double (frame numbers, times, reports).
//
// Every function gives the bytes glibc's printf gives (tests/cpp/
// test_text_equality.cpp checks it against printf and against the code these
// replaced). Natively they use std::to_chars (libstdc++ 12: Ryu); Emscripten
// 3.1.6's libc++ has no floating-point to_chars, so the wasm build uses the
// portable versions below, exact integer arithmetic that the tests compare
// with to_chars. (Emscripten's printf works in software long double: 10x
// slower than natively.)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace gapless {

// Shortest "%.*g" text that parses back to exactly `value`; integers below
// 1e15 as "%.0f" (no exponent: %g would turn 100 into "1e+02").
std::string format_shortest(double value);

// A decimal number, the whole of `text` but for surrounding blanks, with an
// optional sign; correctly rounded (fast_float, as strtod): the same double
// in every build, without the C library's strtod (which the wasm module's
// size budget leaves out). False for anything else, or a non-finite value.
bool parse_decimal(std::string_view text, double* out);

// printf("%.*f", decimals, value), appended to `out`.
void append_fixed(std::string& out, double value, int decimals);

// printf("%.*e" or "%.*E", decimals, value), appended to `out`.
void append_exponent(std::string& out, double value, int decimals, char exponent_char);

namespace number {

// The portable implementations, in every build (the tests compare them with
// the native ones). Each returns false where it does not apply (not finite,
// or too large or small for 128-bit integers); the caller then uses printf.
bool append_fixed_portable(std::string& out, double value, int decimals);
bool append_exponent_portable(std::string& out, double value, int decimals, char exponent_char);
bool append_general_portable(std::string& out, double value, int precision);  // "%.*g"
std::string format_shortest_portable(double value);

// |value| rounded (half to even, as printf) to `digits` significant digits,
// 1 <= digits <= 17: *significand in [10^(digits-1), 10^digits) and
// *exponent10 such that |value| ~ significand * 10^(exponent10 - digits + 1);
// zero gives 0 and 0. False where 128-bit integers do not suffice.
bool round_significant(double value, int digits, std::uint64_t* significand, int* exponent10);

}  // namespace number

}  // namespace gapless
