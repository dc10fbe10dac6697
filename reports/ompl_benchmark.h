#pragma once

// A sweep in OMPL's benchmark data model, for the tools the motion-planning field already has:
// the SQLite database that Planner Arena and ompl_benchmark_statistics.py read, and OMPL's
// benchmark log text (OMPL's doc/markdown/benchmark.md). docs/formats.md lists every property.
//   * one experiment per scene (name "<sweep>.<scene>");
//   * one planner config per planner label, its settings the resolved initializer, params and
//     config of its records;
//   * flight sweeps: one run per flight, one progress row per replan (sim time since the start
//     against iterations, replan time and map clearance);
//   * solves sweeps: one run per solved problem, no progress rows.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace warmstart::reports {

struct BenchmarkProperty {
  std::string name;  // [A-Za-z0-9_] only: the database column
  std::string type;  // BOOLEAN | INTEGER | REAL | ENUM
};

struct BenchmarkPlanner {
  std::string name;
  std::vector<std::pair<std::string, std::string>> settings;  // the common properties
  // Per run, one value per run property as text ("" = missing, booleans 0/1, ENUMs the index).
  std::vector<std::vector<std::string>> runs;
  // Per run, its progress samples, each one value per progress property.
  std::vector<std::vector<std::vector<std::string>>> progress;
};

struct BenchmarkExperiment {
  std::string name;
  double total_time_s = 0;  // wall time of its runs
  double time_limit_s = 0;  // a flight's timeout (0 for solves)
  int run_count = 0;        // runs per planner (the most of any planner)
  std::string setup;
  std::vector<BenchmarkPlanner> planners;
};

struct BenchmarkExport {
  std::string version;  // e.g. "warmstart 0.1.0 (git abc)"
  std::vector<BenchmarkProperty> run_properties, progress_properties;
  std::vector<std::pair<std::string, std::vector<std::string>>> enums;  // name, values 0..n-1
  std::vector<BenchmarkExperiment> experiments;
};

// `runs`: the records of one sweep (LoadRuns, in sweep order).
BenchmarkExport BuildBenchmarkExport(const std::vector<nlohmann::json>& runs,
                                     const std::string& version);

// OMPL's benchmark log of one experiment (one log file per experiment, as OMPL writes them).
std::string OmplBenchmarkLog(const BenchmarkExport& data, const BenchmarkExperiment& experiment);

// Writes (replacing) the SQLite database at `path` in the schema of ompl_benchmark_statistics.py:
// experiments, plannerConfigs, enums, runs (one column per run property) and progress. An
// InputError names the path when it cannot be written.
void WritePlannerArenaDatabase(const BenchmarkExport& data, const std::string& path);

}  // namespace warmstart::reports
