#pragma once

// Number formatting shared by the report tables.

#include <cmath>
#include <sstream>
#include <string>

namespace warmstart::reports {

// `value` with `digits` decimals; "-" when not finite.
inline std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

// A relative change as a signed percentage with one decimal ("+12.5%"); "-" when not finite.
inline std::string Percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(1);
  out << (fraction >= 0 ? "+" : "") << 100 * fraction << "%";
  return out.str();
}

}  // namespace warmstart::reports
