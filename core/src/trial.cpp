#include "gapless/trial.h"

#include <limits>

namespace gapless {

namespace {

// Millimetres per unit, 0 when unknown: trimmed, compared without case and
// without building a string. One table and one loop (the wasm budget: the
// comparisons written out one by one took 5 KB).
#if defined(__clang__)
__attribute__((minsize, noinline))
#endif
double unit_scale(const std::string& units) {
  struct Unit {
    const char* name;
    double mm;
  };
  static const Unit kUnits[] = {
      {"mm", 1},        {"millimeter", 1},   {"millimeters", 1},  {"millimetre", 1},
      {"millimetres", 1}, {"cm", 10},        {"centimeter", 10},  {"centimeters", 10},
      {"centimetre", 10}, {"centimetres", 10}, {"m", 1000},       {"meter", 1000},
      {"meters", 1000}, {"metre", 1000},     {"metres", 1000},    {"in", 25.4},
      {"inch", 25.4},   {"inches", 25.4}};
  std::size_t begin = 0, end = units.size();
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; };
  while (begin < end && space(units[begin])) ++begin;
  while (end > begin && space(units[end - 1])) --end;
  for (const Unit& u : kUnits) {
    std::size_t i = begin;
    const char* n = u.name;
    for (; *n && i < end; ++n, ++i)
      if ((units[i] >= 'A' && units[i] <= 'Z' ? char(units[i] - 'A' + 'a') : units[i]) != *n) break;
    if (!*n && i == end) return u.mm;
  }
  return 0.0;
}

}  // namespace

double mm_per_unit(const std::string& units) {
  const double scale = unit_scale(units);
  return scale > 0 ? scale : 1.0;
}

bool known_units(const std::string& units) { return unit_scale(units) > 0; }

void normalize_missing(Trial& trial) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i + 2 < trial.xyz.size(); i += 3) {
    double* p = &trial.xyz[i];
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) p[0] = p[1] = p[2] = nan;
  }
}

}  // namespace gapless
