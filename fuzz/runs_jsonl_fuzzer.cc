// libFuzzer target: sweep records (reports::LoadRuns on DIR/runs.jsonl, warmstart.flight/1 or
// warmstart.solves/1), then the tables `warmstart report DIR --table all` builds from them,
// in every format. The input is written to runs.jsonl in a per-process scratch directory.

#include <algorithm>

#include "fuzz/fuzz_support.h"
#include "reports/cases_table.h"
#include "reports/planning_table.h"
#include "reports/run_records.h"
#include "reports/solves_table.h"
#include "reports/tracking_table.h"

namespace {

void Report(std::vector<nlohmann::json> runs) {
  using namespace warmstart::reports;
  SortBySweepIndex(&runs);
  if (runs.empty()) return;
  const std::string reference = DefaultReferencePlanner(runs);
  if (runs.front().value("schema", "") == "warmstart.solves/1") {
    const auto problems = FlattenSolves(runs);
    const MultistartRoles roles = MultistartRolesOf(runs);
    const std::string& cost_reference = roles.cost_reference;
    const std::vector<std::string>& starts = roles.starts;
    const SolvesTable table = BuildSolvesTable(problems, {reference, cost_reference});
    (void)SolvesMarkdown(table);
    (void)SolvesJson(table).dump();
    if (starts.size() >= 2) {
      CasesOptions options;
      options.starts = starts;
      (void)CasesMarkdown(problems, options);
      (void)CasesJson(problems, options).dump();
    }
  } else {
    for (const char* metric : {"reference", "paper-text"}) {
      const PlanningTable table = BuildPlanningTable(runs, reference, metric);
      (void)PlanningMarkdown(table);
      (void)PlanningLatex(table);
      (void)PlanningJson(table).dump();
    }
    (void)TrackingMarkdown(runs);
    (void)TrackingJson(runs).dump();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = warmstart::fuzz::ScratchDir();
  warmstart::fuzz::WriteFile(dir + "/runs.jsonl", data, size);
  warmstart::fuzz::ExpectOnlyInputErrors([&] { Report(warmstart::reports::LoadRuns({dir})); });
  return 0;
}
