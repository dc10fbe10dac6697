#pragma once

// Number formatting shared by the report tables (text and JSON).

#include <cmath>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "reports/statistics.h"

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

// "20 clusters, deff 1.35": the independent units of a comparison and its design effect
// (RatioDesignEffect); "deff -" when it is undefined.
inline std::string ClustersText(int clusters, double design_effect) {
  return std::to_string(clusters) + " clusters, deff " + Fixed(design_effect, 2);
}

// A JSON number, or null when not finite (JSON has no NaN or infinity).
inline nlohmann::json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

// A paired comparison's fields: pairs, clusters, the change, its 95% interval, the permutation p
// (primary), the Wilcoxon p (robustness), the design effect, and the margin test when there is one.
inline nlohmann::json PairedChangeJson(const PairedChange& c) {
  nlohmann::json j = {{"pairs", c.pairs},
                      {"clusters", c.clusters},
                      {"relative_change", JsonNumber(c.relative_change)},
                      {"bootstrap95", {JsonNumber(c.bootstrap.low), JsonNumber(c.bootstrap.high)}},
                      {"permutation_p", JsonNumber(c.permutation_p)},
                      {"wilcoxon_p", JsonNumber(c.wilcoxon_p)},
                      {"design_effect", JsonNumber(c.design_effect)}};
  if (std::isfinite(c.margin_test.p)) {
    j["margin_test"] = {{"upper_margin", JsonNumber(c.margin_test.upper_margin)},
                        {"p", JsonNumber(c.margin_test.p)},
                        {"shown", c.margin_test.Shown()}};
  }
  return j;
}

}  // namespace warmstart::reports
