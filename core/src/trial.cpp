#include "gapless/trial.h"

#include <limits>

namespace gapless {

double mm_per_unit(const std::string& units) {
  std::size_t begin = 0, end = units.size();
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0'; };
  while (begin < end && space(units[begin])) ++begin;
  while (end > begin && space(units[end - 1])) --end;
  std::string u;
  for (std::size_t i = begin; i < end; ++i)
    u += static_cast<char>(units[i] >= 'A' && units[i] <= 'Z' ? units[i] - 'A' + 'a' : units[i]);
  if (u == "mm") return 1.0;
  if (u == "cm") return 10.0;
  if (u == "m") return 1000.0;
  if (u == "in" || u == "inch" || u == "inches") return 25.4;
  return 1.0;
}

bool known_units(const std::string& units) {
  if (mm_per_unit(units) != 1.0) return true;
  std::string u;
  for (char c : units)
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n' && c != '\0')
      u += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return u == "mm";
}

void normalize_missing(Trial& trial) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i + 2 < trial.xyz.size(); i += 3) {
    double* p = &trial.xyz[i];
    if (std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2])) p[0] = p[1] = p[2] = nan;
  }
}

}  // namespace gapless
