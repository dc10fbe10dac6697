#include "reports/cases_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>
#include <sstream>

#include "common/error.h"
#include "reports/number_format.h"
#include "reports/run_records.h"
#include "reports/statistics.h"

namespace warmstart::reports {
namespace {

// Distances between corresponding samples of two paths; empty when they do not match.
std::vector<double> SampleDistances(const SolvedProblem& a, const SolvedProblem& b) {
  std::vector<double> out;
  if (a.path.empty() || a.path.size() != b.path.size()) return out;
  for (size_t i = 0; i < a.path.size(); ++i) {
    double s = 0;
    for (size_t k = 0; k < a.path[i].size() && k < b.path[i].size(); ++k) {
      s += (a.path[i][k] - b.path[i][k]) * (a.path[i][k] - b.path[i][k]);
    }
    out.push_back(std::sqrt(s));
  }
  return out;
}

// Largest / mean distance between corresponding samples (inf when the paths do not match).
double MaxDistance(const SolvedProblem& a, const SolvedProblem& b) {
  const std::vector<double> d = SampleDistances(a, b);
  return d.empty() ? std::numeric_limits<double>::infinity() : *std::max_element(d.begin(), d.end());
}

double MeanDistance(const SolvedProblem& a, const SolvedProblem& b) {
  const std::vector<double> d = SampleDistances(a, b);
  return d.empty() ? std::numeric_limits<double>::infinity() : Mean(d);
}

struct Case {
  std::string pair_key, scene;
  double spread = 0;
  std::vector<const SolvedProblem*> starts;                  // in options.starts order
  std::vector<std::pair<std::string, const SolvedProblem*>> others;  // other planners
};

struct CasesAnalysis {
  std::vector<std::string> others;   // planners that are not starts
  std::vector<Case> eligible;        // every start accepted, in first-seen order
  std::vector<const Case*> ranked;   // distinct optima, by spread
  std::map<std::string, int> cheapest_start;   // start label -> problems where it is cheapest
  std::map<std::string, int> reaches_best;     // other planner -> cost within 1% of the best
  std::map<std::string, int> others_solved;    // other planner -> eligible problems it solved
  int distinct = 0;
};

// The starts whose optimum `p` lands in (path within distinct_m on average, nearest first,
// joined by " = "), or "none"; and the distance to the nearest.
std::pair<std::string, double> LandsIn(const Case& c, const SolvedProblem& p,
                                       const std::vector<std::string>& labels, double distinct_m) {
  std::vector<std::pair<double, std::string>> near;
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < c.starts.size(); ++i) {
    const double d = MeanDistance(*c.starts[i], p);
    nearest = std::min(nearest, d);
    if (d <= distinct_m) near.emplace_back(d, labels[i]);
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::string text;
  for (const auto& [d, label] : near) text += (text.empty() ? "" : " = ") + label;
  return {text.empty() ? "none" : text, nearest};
}

void RequireStartsSolved(const std::vector<SolvedProblem>& problems,
                         const std::vector<std::string>& starts) {
  for (const auto& label : starts) {
    bool found = false;
    for (const auto& p : problems) found = found || p.planner == label;
    if (!found) {
      throw InputError("cases table: no problems solved by start planner \"" + label + "\"");
    }
  }
}

// The case of problem `key` out of its results by planner, or false where a start has no
// result (no finite cost or no path).
bool MakeCase(const std::string& key, const std::map<std::string, const SolvedProblem*>& solved,
              const std::vector<std::string>& starts, const std::vector<std::string>& others,
              Case* out) {
  Case& c = *out;
  c.pair_key = key;
  for (const auto& label : starts) {
    auto it = solved.find(label);
    if (it == solved.end() || !std::isfinite(it->second->cost) || it->second->path.empty()) {
      return false;
    }
    c.starts.push_back(it->second);
  }
  c.scene = c.starts.front()->scene;
  for (const auto& other : others) {
    auto it = solved.find(other);
    c.others.emplace_back(other, it == solved.end() ? nullptr : it->second);
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* s : c.starts) {
    lo = std::min(lo, s->cost);
    hi = std::max(hi, s->cost);
  }
  c.spread = lo > 0 ? (hi - lo) / lo : 0;
  return true;
}

// Counts `c` (an element of a->eligible): its cheapest start, the other planners that reach that
// start's cost, and whether its starts end in distinct optima (then it is a candidate case).
void CountCase(const Case& c, const CasesOptions& options, CasesAnalysis* a) {
  size_t cheapest = 0;
  for (size_t i = 1; i < c.starts.size(); ++i) {
    if (c.starts[i]->cost < c.starts[cheapest]->cost) cheapest = i;
  }
  ++a->cheapest_start[options.starts[cheapest]];
  for (const auto& [label, p] : c.others) {
    if (p == nullptr || !p->accepted || !std::isfinite(p->cost)) continue;
    ++a->others_solved[label];
    if (p->cost <= 1.01 * c.starts[cheapest]->cost) ++a->reaches_best[label];
  }
  double separation = 0;
  for (size_t i = 0; i < c.starts.size(); ++i) {
    for (size_t j = i + 1; j < c.starts.size(); ++j) {
      separation = std::max(separation, MaxDistance(*c.starts[i], *c.starts[j]));
    }
  }
  if (separation > options.distinct_m) {
    ++a->distinct;
    a->ranked.push_back(&c);
  }
}

// Cases where every start is flyable first (distinct feasible optima, as in the paper), then
// those where a start ends in a rejected (colliding) optimum; each by cost spread. Keeps the
// first `cases`.
void RankCases(int cases, std::vector<const Case*>* ranked) {
  auto all_accepted = [](const Case* c) {
    return std::all_of(c->starts.begin(), c->starts.end(),
                       [](const SolvedProblem* p) { return p->accepted; });
  };
  std::stable_sort(ranked->begin(), ranked->end(), [&](const Case* x, const Case* y) {
    if (all_accepted(x) != all_accepted(y)) return all_accepted(x);
    return x->spread > y->spread;
  });
  if (static_cast<int>(ranked->size()) > cases) ranked->resize(cases);
}

CasesAnalysis Analyse(const std::vector<SolvedProblem>& problems, const CasesOptions& options) {
  if (options.starts.size() < 2) {
    throw InputError("cases table: expected at least two start planners (e.g. the multistart "
                     "expert's straight, left and right starts as separate planners)");
  }
  CasesAnalysis a;
  std::map<std::string, std::map<std::string, const SolvedProblem*>> by_key;
  std::vector<std::string> keys;
  for (const auto& p : problems) {
    if (std::find(options.starts.begin(), options.starts.end(), p.planner) == options.starts.end()) {
      AddOnce(&a.others, p.planner);
    }
    if (!by_key.count(p.pair_key)) keys.push_back(p.pair_key);
    by_key[p.pair_key][p.planner] = &p;
  }
  RequireStartsSolved(problems, options.starts);
  for (const auto& key : keys) {
    Case c;
    if (MakeCase(key, by_key[key], options.starts, a.others, &c)) {
      a.eligible.push_back(std::move(c));
    }
  }
  for (const auto& c : a.eligible) CountCase(c, options, &a);
  RankCases(options.cases, &a.ranked);
  return a;
}

// The three rows of case `number`: the cost, the time and where the other planners land.
void WriteCaseRows(const Case& c, int number, const CasesOptions& options, std::ostream& s) {
  double best_cost = std::numeric_limits<double>::infinity();
  double best_time = best_cost;
  for (const auto* p : c.starts) {
    best_cost = std::min(best_cost, p->cost);
    best_time = std::min(best_time, p->total_ms);
  }
  auto bold = [](const std::string& text, bool on) { return on ? "**" + text + "**" : text; };
  s << "| Case " << number << " (" << c.starts.front()->label << ") | Trajectory cost |";
  // Bold: the best of the starts (as the paper's table), not the other planners.
  auto cost = [&](const SolvedProblem* p, bool is_start) {
    if (p == nullptr) return std::string("-");
    return bold(Fixed(p->cost, 2), is_start && p->cost == best_cost) +
           (p->accepted ? "" : " (rejected)");
  };
  for (const auto* p : c.starts) s << " " << cost(p, true) << " |";
  for (const auto& [label, p] : c.others) s << " " << cost(p, false) << " |";
  s << "\n| | Computation time (ms) |";
  for (const auto* p : c.starts) s << " " << bold(Fixed(p->total_ms, 3), p->total_ms == best_time) << " |";
  for (const auto& [label, p] : c.others) s << " " << (p ? Fixed(p->total_ms, 3) : "-") << " |";
  s << "\n| | Lands in |";
  for (size_t i = 0; i < c.starts.size(); ++i) s << " |";
  for (const auto& [label, p] : c.others) {
    if (p == nullptr || p->path.empty()) {
      s << " - |";
      continue;
    }
    const auto [starts, distance] = LandsIn(c, *p, options.starts, options.distinct_m);
    s << " " << starts << " (" << Fixed(distance, 2) << " m) |";
  }
  s << "\n";
}

// The counts over all problems after the cases.
void WriteCaseCounts(const CasesAnalysis& a, const CasesOptions& options, std::ostream& s) {
  s << "\n(rejected): the flight would not fly it (map clearance below the vehicle radius).\n\n"
    << a.eligible.size() << " problems solved by every start; " << a.distinct
    << " of them with results in different local optima (two start paths more than "
    << Fixed(options.distinct_m, 2) << " m apart). Cases: the " << a.ranked.size()
    << " of those with the largest cost spread. Cheapest start:";
  for (const auto& label : options.starts) {
    s << " " << label << " " << (a.cheapest_start.count(label) ? a.cheapest_start.at(label) : 0);
  }
  s << ".";
  for (const auto& label : a.others) {
    const int solved = a.others_solved.count(label) ? a.others_solved.at(label) : 0;
    const int best = a.reaches_best.count(label) ? a.reaches_best.at(label) : 0;
    s << " " << label << " reaches the best start's cost (within 1%) in " << best << " of "
      << solved << ".";
  }
  s << "\n";
}

}  // namespace

std::string CasesMarkdown(const std::vector<SolvedProblem>& problems, const CasesOptions& options) {
  const CasesAnalysis a = Analyse(problems, options);
  std::ostringstream s;
  s << "| Case | Metric |";
  for (const auto& label : options.starts) s << " " << label << " start |";
  for (const auto& label : a.others) s << " " << label << " |";
  s << "\n|---|---|";
  for (size_t i = 0; i < options.starts.size() + a.others.size(); ++i) s << "---:|";
  s << "\n";
  int number = 0;
  for (const Case* c : a.ranked) WriteCaseRows(*c, ++number, options, s);
  WriteCaseCounts(a, options, s);
  return s.str();
}

nlohmann::json CasesJson(const std::vector<SolvedProblem>& problems, const CasesOptions& options) {
  const CasesAnalysis a = Analyse(problems, options);
  nlohmann::json cases = nlohmann::json::array();
  for (const Case* c : a.ranked) {
    nlohmann::json entry = {{"problem", c->pair_key},
                            {"label", c->starts.front()->label},
                            {"cost_spread", c->spread}};
    for (size_t i = 0; i < c->starts.size(); ++i) {
      entry["starts"][options.starts[i]] = {{"cost", c->starts[i]->cost},
                                            {"total_ms", c->starts[i]->total_ms},
                                            {"lateral_offset_m", c->starts[i]->lateral_offset_m}};
    }
    for (const auto& [label, p] : c->others) {
      if (p == nullptr) continue;
      const auto [start, distance] = LandsIn(*c, *p, options.starts, options.distinct_m);
      entry["others"][label] = {{"cost", JsonNumber(p->cost)},
                                {"total_ms", p->total_ms},
                                {"lands_in", start},
                                {"distance_m", JsonNumber(distance)}};
    }
    cases.push_back(entry);
  }
  return {{"starts", options.starts},
          {"eligible_problems", a.eligible.size()},
          {"distinct_optima_problems", a.distinct},
          {"cheapest_start", a.cheapest_start},
          {"reaches_best_start", a.reaches_best},
          {"others_solved", a.others_solved},
          {"cases", cases}};
}

}  // namespace warmstart::reports
