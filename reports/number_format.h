#pragma once

// Number formatting shared by the report tables (text and JSON).

#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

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

// Counts with their shares of `total`, in the order of the keys: "gradient 40 (77%),
// relative_cost 12 (23%)".
inline std::string CountsWithShares(const std::map<std::string, int>& counts, int total) {
  std::string text;
  for (const auto& [name, n] : counts) {
    if (!text.empty()) text += ", ";
    text += name + " " + std::to_string(n) + " (" + Fixed(100.0 * n / total, 0) + "%)";
  }
  return text;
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

// A p-value: three significant digits down to 0.001, then "<0.001"; "-" when not finite.
inline std::string PValue(double p) {
  if (!std::isfinite(p)) return "-";
  if (p < 0.001) return "<0.001";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(3);
  out << p;
  return out.str();
}

// "p=0.012", or "p<0.001"; `name` replaces "p" (e.g. "Holm p").
inline std::string PEquals(double p, const std::string& name = "p") {
  const std::string value = PValue(p);
  return name + (value[0] == '<' ? "" : "=") + value;
}

// A JSON number, or null when not finite (JSON has no NaN or infinity).
inline nlohmann::json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

}  // namespace warmstart::reports
