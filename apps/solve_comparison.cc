#include "apps/solve_comparison.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "apps/solve_svg.h"
#include "common/error.h"
#include "common/json_reader.h"

namespace warmstart::apps {
namespace {

std::vector<std::string> SplitNames(const std::string& list) {
  if (list.empty() || list.front() == ',' || list.back() == ',' ||
      list.find(",,") != std::string::npos) {
    throw InputError("--initializer: expected names separated by commas, got \"" + list + "\"");
  }
  std::vector<std::string> names;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw InputError("--initializer: \"" + name + "\" is listed twice");
    }
    names.push_back(name);
  }
  return names;
}

struct Skipped {
  std::string name, reason;
};

// The initializers to compare, each made with its entry of --params (an object keyed by
// initializer name). Under --all, one that cannot run here is skipped with its reason.
std::vector<ChosenInitializer> ChooseSeveral(const SolveOptions& opt,
                                             const worlds::ProblemFile& problem,
                                             const InitializerRegistry& registry,
                                             std::vector<Skipped>* skipped) {
  std::vector<std::string> names;
  if (opt.all) {
    if (problem.initial_guess && !registry.Contains("initial_guess")) {
      names.push_back("initial_guess");
    }
    for (const std::string& name : registry.Names()) names.push_back(name);
  } else {
    names = SplitNames(opt.initializer);
  }
  const nlohmann::json params = ParseParams(opt);
  if (!params.is_object()) {
    throw InputError("--params: expected a JSON object keyed by initializer name");
  }
  for (const auto& [key, value] : params.items()) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      throw InputError("--params: \"" + key +
                       "\" is not one of the initializers solved (with several initializers, "
                       "--params is an object keyed by initializer name)");
    }
  }
  std::vector<ChosenInitializer> chosen;
  for (const std::string& name : names) {
    const nlohmann::json own = params.contains(name) ? params[name] : nlohmann::json::object();
    if (opt.all && registry.Contains(name) && !registry.Info(name).available) {
      skipped->push_back({name, registry.Info(name).unavailable_reason});
      continue;
    }
    try {
      chosen.push_back(MakeChosen(name, own, "--params." + name, problem, registry));
    } catch (const InputError& e) {
      if (!opt.all) throw;
      skipped->push_back({name, e.what()});  // e.g. a model file that is missing
    }
  }
  return chosen;
}

std::string FormatNumber(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// One row per solve: the record's iterations, evaluations and stop reason (its kept solve's),
// the wall times, the final cost, the flights' verdict. "-" where nothing was optimized.
void PrintSolveTable(const std::string& problem_file, const std::vector<SolveRun>& runs,
                     const std::vector<Skipped>& skipped) {
  const std::vector<std::string> header = {"initializer", "iterations", "evaluations",
                                           "stop",        "init_ms",    "opt_ms",
                                           "total_ms",    "cost",       "accepted"};
  std::vector<std::vector<std::string>> rows;
  int accepted = 0;
  for (const SolveRun& run : runs) {
    const nlohmann::json& r = run.record;
    const bool optimized = run.result.optimization.ok();
    accepted += run.verdict.accepted() ? 1 : 0;
    rows.push_back(
        {run.name, optimized ? std::to_string(r["iterations"].get<int>()) : "-",
         optimized ? std::to_string(r["evaluations"].get<int>()) : "-",
         optimized ? r["stop_reason"].get<std::string>() : r["status"].get<std::string>(),
         FormatNumber("%.3f", run.result.init_wall_ms),
         FormatNumber("%.3f", run.result.opt_wall_ms),
         FormatNumber("%.3f", run.result.total_wall_ms),
         optimized ? FormatNumber("%.6g", r["cost"]["total"].get<double>()) : "-",
         run.verdict.accepted() ? "yes" : "no (" + run.verdict.reject_reason + ")"});
  }
  std::vector<size_t> width(header.size());
  for (size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  auto print = [&](const std::vector<std::string>& row) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      const bool left_aligned = c == 0 || c == 3 || c + 1 == row.size();
      const std::string pad(width[c] - row[c].size(), ' ');
      line += (c ? "  " : "") +
              (left_aligned ? row[c] + (c + 1 == row.size() ? "" : pad) : pad + row[c]);
    }
    std::cout << line << "\n";
  };
  std::cout << "solve " << problem_file << " with " << runs.size() << " initializers: " << accepted
            << " accepted\n";
  print(header);
  for (const auto& row : rows) print(row);
  for (const Skipped& s : skipped) std::cout << "skipped " << s.name << ": " << s.reason << "\n";
}

// The warmstart.solve-comparison/1 record (docs/formats.md).
nlohmann::json ComparisonRecord(const SolveOptions& opt, const SolveSetup& setup,
                                const std::vector<SolveRun>& runs,
                                const std::vector<Skipped>& skipped) {
  nlohmann::json out;
  out["schema"] = "warmstart.solve-comparison/1";
  out["problem_file"] = setup.problem.source;
  out["seed"] = opt.seed;
  out["initializers"] = nlohmann::json::array();
  out["solves"] = nlohmann::json::array();
  int accepted = 0;
  for (const SolveRun& run : runs) {
    out["initializers"].push_back(run.name);
    out["solves"].push_back(run.record);
    accepted += run.verdict.accepted() ? 1 : 0;
  }
  out["accepted_count"] = accepted;
  out["skipped"] = nlohmann::json::array();
  for (const Skipped& s : skipped)
    out["skipped"].push_back({{"initializer", s.name}, {"reason", s.reason}});
  return out;
}

}  // namespace

int RunSolveComparison(const SolveOptions& opt, const SolveSetup& setup,
                       const InitializerRegistry& registry) {
  std::vector<Skipped> skipped;
  std::vector<ChosenInitializer> chosen = ChooseSeveral(opt, setup.problem, registry, &skipped);
  std::vector<SolveRun> runs;
  for (ChosenInitializer& c : chosen) runs.push_back(SolveWith(opt, setup, std::move(c)));
  const nlohmann::json out = ComparisonRecord(opt, setup, runs, skipped);
  if (!opt.output.empty()) {
    WriteJsonFile(opt.output, out);
    std::cerr << "wrote " << opt.output << "\n";
  }
  if (!opt.svg.empty()) WriteSolveSvg(opt.svg, setup, runs);
  if (opt.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    PrintSolveTable(setup.problem.source, runs, skipped);
  }
  return runs.empty() ? 1 : 0;
}

}  // namespace warmstart::apps
