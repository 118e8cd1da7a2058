#include "gapless/trial.h"

#include <limits>

namespace gapless {

namespace {

// Millimetres per unit, 0 when unknown: trimmed, compared without case and
// without building a string (the wasm budget).
double unit_scale(const std::string& units) {
  std::size_t begin = 0, end = units.size();
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; };
  while (begin < end && space(units[begin])) ++begin;
  while (end > begin && space(units[end - 1])) --end;
  auto is = [&](const char* name) {
    std::size_t i = begin;
    for (; *name && i < end; ++name, ++i) {
      const char c = units[i] >= 'A' && units[i] <= 'Z' ? char(units[i] - 'A' + 'a') : units[i];
      if (c != *name) return false;
    }
    return !*name && i == end;
  };
  if (is("mm") || is("millimeter") || is("millimeters") || is("millimetre") || is("millimetres"))
    return 1.0;
  if (is("cm") || is("centimeter") || is("centimeters") || is("centimetre") || is("centimetres"))
    return 10.0;
  if (is("m") || is("meter") || is("meters") || is("metre") || is("metres")) return 1000.0;
  if (is("in") || is("inch") || is("inches")) return 25.4;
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
