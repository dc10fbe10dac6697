#pragma once

// The multimodality study (the paper's Table cost_of_cases) of a "solves" sweep: the problems
// whose start planners end in different local optima, and where the other planners land.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reports/solves_table.h"

namespace warmstart::reports {

// Among the problems every `starts` planner returned a trajectory for (accepted or not: a start
// may end in a colliding optimum), those whose results lie in different local optima (two paths
// more than distinct_m apart at some sample), ranked by the spread of their costs
// ((max - min) / min); the first `cases` with the cost and time of each start, and for each other
// planner its cost, time and the start whose optimum it lands in (nearest path, mean distance;
// "none" when that is more than distinct_m). Ends with counts over all problems: how often each
// start is the cheapest, and how often each other planner reaches (within 1%) the cheapest of the
// starts.
struct CasesOptions {
  std::vector<std::string> starts;  // planner labels, e.g. straight, left, right
  int cases = 3;
  double distinct_m = 0.3;
};
std::string CasesMarkdown(const std::vector<SolvedProblem>& problems, const CasesOptions& options);
nlohmann::json CasesJson(const std::vector<SolvedProblem>& problems, const CasesOptions& options);

}  // namespace warmstart::reports
