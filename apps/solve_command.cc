#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/commands.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "mapping/esdf.h"
#include "mapping/mapping_config.h"
#include "mapping/occupancy_map.h"
#include "optimizer/config_json.h"
#include "planning/planner.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "sim/flight.h"
#include "sim/plan_verdict.h"
#include "worlds/known_map.h"
#include "worlds/problem_file.h"
#include "worlds/top_view_svg.h"

namespace warmstart::apps {
namespace {

// An initializer that returns the problem file's own initial guess.
class GivenGuessInitializer : public Initializer {
 public:
  explicit GivenGuessInitializer(InitialGuess guess) : guess_(std::move(guess)) {}
  InitResult Initialize(const Observation&, const Deadline&) const override {
    InitResult result;
    result.status = InitStatus::kOk;
    result.candidates = {guess_};
    return result;
  }

 private:
  InitialGuess guess_;
};

nlohmann::json GuessToJson(const InitialGuess& guess) {
  return {{"waypoints", ColumnsToJson(guess.waypoints)}, {"durations_s", ToJson(guess.durations_s)}};
}

nlohmann::json FiniteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json SamplesToJson(const Trajectory& trajectory, double step_s) {
  nlohmann::json samples = nlohmann::json::array();
  if (trajectory.empty()) return samples;
  const int count = static_cast<int>(std::floor(trajectory.duration_s() / step_s + 1e-9));
  for (int k = 0; k <= count; ++k) {
    const double t = k * step_s;
    samples.push_back({{"t", t},
                       {"position", ToJson(trajectory.Evaluate(t, 0))},
                       {"velocity", ToJson(trajectory.Evaluate(t, 1))}});
  }
  return samples;
}

struct SolveOptions {
  std::string problem_file;
  std::string initializer;  // one name, or several separated by commas
  bool all = false;         // --all: every registered initializer
  std::string params = "{}";
  std::string output;
  uint64_t seed = 0;
  double init_budget_ms = 0;
  double accept_min_clearance_m = sim::FlightConfig{}.accept_min_clearance_m;
  double accept_max_speed_ratio = 1.5;
  std::string retry;  // --retry: "paper", "reference" or "off"; empty: the problem's, else off
  bool json = false;
  std::string svg;       // --svg: the map, each guess and each solution
  bool history = false;  // --history: each solve's cost and gradient norm per iteration
};

// The retry protocol of a solve: --retry, else the problem file's "retry", else off.
RetryPolicy RetryOf(const SolveOptions& opt, const worlds::ProblemFile& problem) {
  RetryPolicy retry;
  const bool from_flag = !opt.retry.empty();
  if (!from_flag && problem.retry.is_null()) return retry;
  const nlohmann::json given = {{"retry", from_flag ? nlohmann::json(opt.retry) : problem.retry}};
  JsonObjectReader reader(given, from_flag ? "--retry" : problem.source, "");
  sim::ReadRetry(&reader, &retry);
  return retry;
}

// The map the planner sees: the true world rasterised ("known"), or an online map built from
// one depth view at the drone pose ("depth").
struct SolveMap {
  std::shared_ptr<const MapView> map;
  std::string policy = "known";
  DepthImage depth;
  nlohmann::json depth_map_info;  // null for known maps
};

SolveMap BuildSolveMap(const worlds::ProblemFile& problem) {
  SolveMap out;
  if (problem.map_source == "known") {
    worlds::KnownMapConfig map_config;
    map_config.altitude_m = problem.start.position.z();
    map_config.dimension = problem.dimension;
    out.map = worlds::MakeKnownMap(problem.world, map_config);
    return out;
  }
  const sensors::DepthCamera camera(problem.world);
  mapping::OccupancyMap occupancy(sensors::MappingConfigForWorld(
      problem.world, problem.dimension, problem.start.position.z()));
  sensors::IntegratedView view = sensors::RenderAndIntegrate(camera, problem.pose, 0.0, &occupancy);
  out.depth = std::move(view.depth);
  const auto snapshot = occupancy.Snapshot();
  const mapping::CellCounts counts = mapping::CountCells(*snapshot);
  out.policy = std::string(snapshot->unknown_policy_name());
  out.depth_map_info = {{"mapping", mapping::ToJson(occupancy.config())},
                        {"hit_fraction", sensors::HitFraction(out.depth)},
                        {"occupied_cells", counts.occupied},
                        {"free_cells", counts.free},
                        {"unknown_cells", counts.unknown},
                        {"render_time_ms", view.render_ms},
                        {"integrate_time_ms", view.integrate_ms}};
  out.map = snapshot;
  return out;
}

Observation ObservationOf(const worlds::ProblemFile& problem, const SolveMap& map, uint64_t seed,
                          const optimizer::OptimizerConfig& config) {
  Observation obs;
  if (problem.map_source != "known") obs.depth = &map.depth;
  obs.T_world_body = problem.pose;
  obs.body_velocity = problem.pose.linear().transpose() * problem.velocity;
  obs.start = problem.start;
  obs.target = problem.target;
  obs.map = map.map.get();
  obs.piece_count = problem.pieces;
  obs.dimension = problem.dimension;
  obs.seed = seed;
  ApplyOptimizerSettings(config, &obs);
  return obs;
}

// --initializer (with --params), else the problem's own initial guess, else uniform.
struct ChosenInitializer {
  std::string name;
  std::unique_ptr<Initializer> initializer;
  nlohmann::json config = nlohmann::json::object();
  bool optimize = true;  // false for NN-only planners (InitializerInfo::optimize_candidates)
};

nlohmann::json ParseParams(const SolveOptions& opt) {
  try {
    return nlohmann::json::parse(opt.params);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("--params: expected a JSON object: ") + e.what());
  }
}

// The registered initializer `name` with `params`, or "initial_guess": the problem's own guess.
ChosenInitializer MakeChosen(const std::string& name, const nlohmann::json& params,
                             const std::string& params_source, const worlds::ProblemFile& problem,
                             const InitializerRegistry& registry) {
  ChosenInitializer chosen;
  chosen.name = name;
  if (name == "initial_guess" && problem.initial_guess && !registry.Contains(name)) {
    chosen.initializer = std::make_unique<GivenGuessInitializer>(*problem.initial_guess);
    return chosen;
  }
  chosen.initializer = registry.Make(name, params, params_source);
  chosen.optimize = registry.Info(name).optimize_candidates;
  chosen.config = params;
  return chosen;
}

ChosenInitializer ChooseInitializer(const SolveOptions& opt, const worlds::ProblemFile& problem,
                                    const InitializerRegistry& registry) {
  std::string name = opt.initializer;
  if (name.empty()) name = problem.initial_guess ? "initial_guess" : "uniform";
  if (name == "initial_guess" && problem.initial_guess) {
    return MakeChosen(name, {}, "--params", problem, registry);
  }
  return MakeChosen(name, ParseParams(opt), "--params", problem, registry);
}

// The warmstart.solve/1 record (docs/formats.md).
nlohmann::json SolveRecord(const SolveOptions& opt, const worlds::ProblemFile& problem,
                           const SolveMap& map, const ChosenInitializer& chosen,
                           const optimizer::OptimizerConfig& config, const RetryPolicy& planner_retry,
                           const PlanResult& result, const sim::FlightConfig& acceptance,
                           const sim::PlanVerdict& verdict) {
  nlohmann::json out;
  out["schema"] = "warmstart.solve/1";
  out["problem_file"] = problem.source;
  out["initializer"] = chosen.name;
  out["initializer_params"] = chosen.config;
  out["map_source"] = problem.map_source;
  out["map_policy"] = map.policy;
  if (!map.depth_map_info.is_null()) out["depth_map"] = map.depth_map_info;
  out["seed"] = opt.seed;
  out["init_status"] = ToString(result.init.status);
  out["init_message"] = result.init.message;
  out["init_metrics"] = result.init.metrics;
  out["used_fallback"] = result.used_fallback;
  out["optimized"] = chosen.optimize;
  out["ok"] = result.ok && verdict.accepted();
  out["accepted"] = verdict.accepted();
  out["rejection_reason"] = verdict.reject_reason;
  out["map_clearance_m"] = FiniteOrNull(verdict.min_map_clearance_m);
  out["max_speed_mps"] = verdict.max_speed_mps;
  out["max_acceleration_mps2"] = verdict.max_acceleration_mps2;
  out["acceptance"] = {{"min_clearance_m", acceptance.accept_min_clearance_m},
                       {"max_speed_ratio", acceptance.accept_max_speed_ratio}};
  out["init_time_ms"] = result.init_wall_ms;
  out["opt_time_ms"] = result.opt_wall_ms;
  out["total_time_ms"] = result.total_wall_ms;
  out["init_cpu_ms"] = result.init_cpu_ms;
  out["opt_cpu_ms"] = result.opt_cpu_ms;
  nlohmann::json candidates = nlohmann::json::array();
  for (size_t i = 0; i < result.optimization.candidates.size(); ++i) {
    const auto& c = result.optimization.candidates[i];
    nlohmann::json entry = optimizer::ToJson(c.stats);
    entry["initial_guess"] = GuessToJson(result.guesses[i]);
    if (c.stats.ok()) entry["solution"] = GuessToJson(c.solution);
    candidates.push_back(entry);
  }
  out["candidates"] = candidates;
  out["best_candidate"] = result.optimization.best_index;
  out["retry"] = WriteJson(planner_retry);
  nlohmann::json attempts = nlohmann::json::array();
  for (const AttemptStats& a : result.attempts) {
    attempts.push_back({{"iterations", a.iterations},
                        {"evaluations", a.evaluations},
                        {"stop_reason", a.stop_reason},
                        {"collision_cost", FiniteOrNull(a.collision_cost)}});
  }
  out["attempts"] = attempts;
  out["kept_attempt"] = result.kept_attempt;
  if (result.optimization.ok()) {
    const auto& best = result.optimization.best();
    out["status"] = optimizer::ToString(best.stats.status);
    out["stop_reason"] = optimizer::ToString(best.stats.stop_reason);
    out["iterations"] = best.stats.iterations;
    out["evaluations"] = best.stats.evaluations;
    out["cost"] = optimizer::ToJson(best.stats.final);
    out["initial_cost"] = optimizer::ToJson(best.stats.initial);
    out["initial_guess"] = GuessToJson(result.guesses[result.optimization.best_index]);
    out["solution"] = GuessToJson(best.solution);
  } else if (!chosen.optimize) {
    out["status"] = result.ok ? "not_optimized" : "invalid_guess";
    if (!result.guesses.empty()) {
      out["initial_guess"] = GuessToJson(result.guesses.front());
      out["solution"] = GuessToJson(result.guesses.front());
    }
  } else {
    out["status"] = result.optimization.candidates.empty()
                        ? "no_candidates"
                        : optimizer::ToString(result.optimization.candidates.front().stats.status);
  }
  out["samples"] = SamplesToJson(result.trajectory, 0.1);
  out["optimizer"] = optimizer::ToJson(config);
  return out;
}

// One line: status, iterations, cost, times, and why a solution was rejected.
void PrintSolveSummary(const nlohmann::json& out, const PlanResult& result,
                       const sim::FlightConfig& acceptance, const sim::PlanVerdict& verdict) {
  std::cout << "solve " << out["problem_file"].get<std::string>() << " with "
            << out["initializer"].get<std::string>() << ": " << out["status"].get<std::string>();
  if (result.optimization.ok()) {
    std::cout << " (" << out["stop_reason"].get<std::string>() << "), iterations "
              << out["iterations"] << ", cost " << out["cost"]["total"].get<double>();
    if (result.attempts.size() > 1) std::cout << ", " << result.attempts.size() << " attempts";
  }
  std::cout << ", init " << result.init_wall_ms << " ms, opt " << result.opt_wall_ms
            << " ms, total " << result.total_wall_ms << " ms"
            << (result.used_fallback ? " (fell back to uniform)" : "");
  if (!verdict.accepted()) {
    std::cout << "; REJECTED: " << verdict.reject_reason;
    if (verdict.reject_reason == "map_clearance") {
      std::cout << " (clearance " << verdict.min_map_clearance_m << " m < "
                << acceptance.accept_min_clearance_m << " m on the solve's map)";
    } else if (verdict.reject_reason == "limits") {
      std::cout << " (peak speed " << verdict.max_speed_mps << " m/s)";
    }
  }
  std::cout << "\n";
}

// What every solve of one problem shares: the map, the observation, the optimizer and the check.
struct SolveSetup {
  worlds::ProblemFile problem;
  optimizer::OptimizerConfig config;
  SolveMap map;
  Observation obs;
  RetryPolicy retry;
  sim::FlightConfig acceptance;
};

SolveSetup PrepareSolve(const SolveOptions& opt) {
  SolveSetup s;
  s.problem = worlds::LoadProblemFile(opt.problem_file);
  s.config = optimizer::OptimizerConfigFromJson(
      JsonObjectReader(s.problem.optimizer_overrides, s.problem.source, "optimizer"), {});
  worlds::CheckGuessDurations(s.problem, s.config.time_map.min_s, s.config.time_map.max_s);
  s.map = BuildSolveMap(s.problem);
  s.obs = ObservationOf(s.problem, s.map, opt.seed, s.config);
  s.retry = RetryOf(opt, s.problem);
  // The flights' own check, on the solve's own map.
  s.acceptance.optimizer = s.config;
  s.acceptance.accept_min_clearance_m = opt.accept_min_clearance_m;
  s.acceptance.accept_max_speed_ratio = opt.accept_max_speed_ratio;
  return s;
}

// One initializer's solve of the problem.
struct SolveRun {
  std::string name;
  PlanResult result;
  sim::PlanVerdict verdict;
  nlohmann::json record;  // warmstart.solve/1
};

nlohmann::json HistoryToJson(const optimizer::IterationHistory& history) {
  std::vector<int> iteration(history.cost.size());
  for (size_t i = 0; i < iteration.size(); ++i) iteration[i] = static_cast<int>(i);
  return {
      {"iteration", iteration}, {"cost", history.cost}, {"gradient_norm", history.gradient_norm}};
}

SolveRun SolveWith(const SolveOptions& opt, const SolveSetup& s, ChosenInitializer chosen) {
  optimizer::MincoOptimizer minco(s.config);
  minco.RecordHistory(opt.history);
  const Planner planner(chosen.name, std::move(chosen.initializer), std::move(minco),
                        chosen.optimize, s.retry);
  const Deadline deadline =
      opt.init_budget_ms > 0 ? Deadline::InMs(opt.init_budget_ms) : Deadline::Never();
  SolveRun run;
  run.name = chosen.name;
  run.result = planner.Plan(s.obs, deadline);
  run.verdict = sim::JudgePlan(run.result, *s.map.map, s.acceptance);
  run.record = SolveRecord(opt, s.problem, s.map, chosen, s.config, s.retry, run.result,
                           s.acceptance, run.verdict);
  if (opt.history) {
    // The kept solve's history beside its iterations, and each candidate's in its entry.
    const auto& candidates = run.result.optimization.candidates;
    for (size_t i = 0; i < candidates.size(); ++i) {
      run.record["candidates"][i]["history"] = HistoryToJson(candidates[i].stats.history);
    }
    if (run.result.optimization.ok()) {
      run.record["history"] = HistoryToJson(run.result.optimization.best().stats.history);
    }
  }
  return run;
}

// --- The SVG picture (--svg): the problem's map with every guess and solution -----------------

// Ten distinguishable colours (matplotlib's "tab10"), one per initializer.
const char* InitializerColour(size_t index) {
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColours[index % 10];
}

std::vector<Eigen::Vector3d> SampleTrajectory(const Trajectory& trajectory, double step_s) {
  std::vector<Eigen::Vector3d> points;
  if (trajectory.empty()) return points;
  const int count = std::max(1, static_cast<int>(std::ceil(trajectory.duration_s() / step_s)));
  for (int k = 0; k <= count; ++k) {
    points.push_back(trajectory.Evaluate(trajectory.duration_s() * k / count, 0));
  }
  return points;
}

// A tick spacing of 1, 2 or 5 times a power of ten giving about `target` ticks over `span_m`.
double TickStep(double span_m, int target) {
  const double raw = span_m / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10 * power;
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The figure: worlds::TopViewSvg of the problem's world (at 1 px per m, so that its pixels are
// metres from the bounds' corner), with the curves drawn into its world-frame group, nested in
// a frame that crops it to the solves, adds axes in metres, a title and a legend.
std::string SolveSvg(const SolveSetup& s, const std::vector<SolveRun>& runs) {
  const optimizer::PlanningProblem problem = ProblemFromObservation(s.obs);
  struct Curves {
    std::vector<std::vector<Eigen::Vector3d>> guesses;
    std::vector<Eigen::Vector3d> solution;
  };
  std::vector<Curves> curves;
  Eigen::Vector2d lo =
      s.problem.start.position.head<2>().cwiseMin(s.problem.target.position.head<2>());
  Eigen::Vector2d hi =
      s.problem.start.position.head<2>().cwiseMax(s.problem.target.position.head<2>());
  auto grow = [&](const std::vector<Eigen::Vector3d>& points) {
    for (const auto& p : points) {
      lo = lo.cwiseMin(p.head<2>());
      hi = hi.cwiseMax(p.head<2>());
    }
  };
  for (const SolveRun& run : runs) {
    Curves c;
    for (const InitialGuess& guess : run.result.guesses) {
      c.guesses.push_back(SampleTrajectory(optimizer::MakeTrajectory(problem, guess), 0.05));
      grow(c.guesses.back());
    }
    c.solution = SampleTrajectory(run.result.trajectory, 0.05);
    grow(c.solution);
    curves.push_back(std::move(c));
  }
  // The view: the curves with a margin, inside the world's bounds.
  const AlignedBox& bounds = s.problem.world.bounds;
  constexpr double kMarginM = 2.0;
  lo = (lo.array() - kMarginM).max(bounds.min.head<2>().array()).matrix();
  hi = (hi.array() + kMarginM).min(bounds.max.head<2>().array()).matrix();
  const double width_m = std::max(hi.x() - lo.x(), 1.0), height_m = std::max(hi.y() - lo.y(), 1.0);
  const double px_per_m = std::clamp(800.0 / std::max(width_m, height_m), 10.0, 200.0);
  const double plot_w = width_m * px_per_m, plot_h = height_m * px_per_m;
  size_t longest_label = 36;  // characters, the longest fixed legend label
  for (const SolveRun& run : runs) {
    longest_label =
        std::max(longest_label, run.name.size() + run.verdict.reject_reason.size() + 13);
  }
  const double left = 60, top = 40, legend_w = 50 + 7.5 * longest_label, bottom = 50;
  const double figure_w = left + plot_w + 20 + legend_w;
  const double figure_h = top + std::max(plot_h, 40.0 + 22.0 * (runs.size() + 6)) + bottom;

  // Curves in world metres, inside TopViewSvg's scale(1,-1) group.
  std::ostringstream curves_svg;
  curves_svg.precision(6);
  auto polyline = [&curves_svg](const std::vector<Eigen::Vector3d>& points, const std::string& cls,
                                const std::string& style) {
    if (points.size() < 2) return;
    curves_svg << "<polyline class=\"" << cls << "\" fill=\"none\" " << style << " points=\"";
    for (const auto& p : points) curves_svg << p.x() << "," << p.y() << " ";
    curves_svg << "\"/>\n";
  };
  if (s.problem.map_source != "known") {  // what the planner saw: the online map's occupied cells
    const double cell_m = s.map.map->resolution();
    const double z = s.problem.start.position.z();
    curves_svg << "<g class=\"occupied\" fill=\"#404040\" fill-opacity=\"0.6\">\n";
    for (double x = lo.x(); x < hi.x(); x += cell_m) {
      for (double y = lo.y(); y < hi.y(); y += cell_m) {
        if (s.map.map->At(Eigen::Vector3d(x + 0.5 * cell_m, y + 0.5 * cell_m, z)) ==
            Occupancy::kOccupied) {
          curves_svg << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << cell_m
                     << "\" height=\"" << cell_m << "\"/>\n";
        }
      }
    }
    curves_svg << "</g>\n";
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string colour = InitializerColour(i);
    const std::string name = EscapeXml(runs[i].name);
    curves_svg << "<g class=\"solve\" data-initializer=\"" << name << "\">\n";
    for (const auto& guess : curves[i].guesses) {
      polyline(guess, "guess",
               "stroke=\"" + colour + "\" stroke-width=\"0.04\" stroke-dasharray=\"0.2,0.12\"");
    }
    // Earlier solutions drawn wider, so that equal ones still show under later ones.
    const double width_m = 0.04 + 0.08 * (runs.size() - i) / runs.size();
    polyline(curves[i].solution, "solution",
             "stroke=\"" + colour + "\" stroke-width=\"" + std::to_string(width_m) + "\"");
    curves_svg << "</g>\n";
  }
  const Eigen::Vector3d& start = s.problem.start.position;
  const Eigen::Vector3d& target = s.problem.target.position;
  curves_svg << "<circle class=\"problem-start\" cx=\"" << start.x() << "\" cy=\"" << start.y()
             << "\" r=\"0.15\" fill=\"white\" stroke=\"black\" stroke-width=\"0.05\"/>\n";
  curves_svg << "<rect class=\"problem-target\" x=\"" << target.x() - 0.15 << "\" y=\""
             << target.y() - 0.15
             << "\" width=\"0.3\" height=\"0.3\" fill=\"black\" stroke=\"black\"/>\n";
  std::string map_svg = worlds::TopViewSvg(s.problem.world, 1.0);
  const std::string anchor = "</g>\n</svg>";
  const size_t at = map_svg.rfind(anchor);
  map_svg.insert(at == std::string::npos ? map_svg.size() : at, curves_svg.str());

  std::ostringstream svg;
  svg.precision(6);
  auto to_px = [&](double x_m, double y_m) {
    return Eigen::Vector2d(left + (x_m - lo.x()) * px_per_m, top + (hi.y() - y_m) * px_per_m);
  };
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << figure_w << "\" height=\""
      << figure_h << "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg << "<text class=\"title\" x=\"" << left << "\" y=\"24\" font-size=\"15\">"
      << EscapeXml(s.problem.source) << ": " << runs.size() << " initializer"
      << (runs.size() == 1 ? "" : "s") << ", map " << EscapeXml(s.problem.map_source) << ", seed "
      << s.obs.seed << "</text>\n";
  // The map, cropped: its pixel (u, v) is the world point (min.x + u, max.y - v).
  svg << "<svg class=\"map\" x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w
      << "\" height=\"" << plot_h << "\" viewBox=\"" << lo.x() - bounds.min.x() << " "
      << bounds.max.y() - hi.y() << " " << width_m << " " << height_m
      << "\" preserveAspectRatio=\"none\">\n"
      << map_svg << "</svg>\n";
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
      << plot_h << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Axes in metres.
  svg << "<g class=\"axes\" stroke=\"black\">\n";
  const double step_x = TickStep(width_m, 8), step_y = TickStep(height_m, 6);
  for (double x = std::ceil(lo.x() / step_x) * step_x; x <= hi.x() + 1e-9; x += step_x) {
    const Eigen::Vector2d p = to_px(x, lo.y());
    svg << "<line x1=\"" << p.x() << "\" y1=\"" << p.y() << "\" x2=\"" << p.x() << "\" y2=\""
        << p.y() + 5 << "\"/><text class=\"tick\" x=\"" << p.x() << "\" y=\"" << p.y() + 18
        << "\" text-anchor=\"middle\" stroke=\"none\">" << (std::abs(x) < 1e-9 ? 0.0 : x)
        << "</text>\n";
  }
  for (double y = std::ceil(lo.y() / step_y) * step_y; y <= hi.y() + 1e-9; y += step_y) {
    const Eigen::Vector2d p = to_px(lo.x(), y);
    svg << "<line x1=\"" << p.x() - 5 << "\" y1=\"" << p.y() << "\" x2=\"" << p.x() << "\" y2=\""
        << p.y() << "\"/><text class=\"tick\" x=\"" << p.x() - 8 << "\" y=\"" << p.y() + 4
        << "\" text-anchor=\"end\" stroke=\"none\">" << (std::abs(y) < 1e-9 ? 0.0 : y)
        << "</text>\n";
  }
  svg << "<text class=\"axis-label\" x=\"" << left + 0.5 * plot_w << "\" y=\"" << top + plot_h + 38
      << "\" text-anchor=\"middle\" stroke=\"none\">x (m)</text>\n";
  svg << "<text class=\"axis-label\" transform=\"translate(16," << top + 0.5 * plot_h
      << ") rotate(-90)\" text-anchor=\"middle\" stroke=\"none\">y (m)</text>\n";
  svg << "</g>\n";
  // The legend: one entry per initializer, then the line styles and markers.
  const double lx = left + plot_w + 20;
  double ly = top + 10;
  svg << "<g class=\"legend\">\n";
  for (size_t i = 0; i < runs.size(); ++i, ly += 22) {
    const std::string verdict =
        runs[i].verdict.accepted() ? "accepted" : "rejected: " + runs[i].verdict.reject_reason;
    svg << "<g class=\"legend-entry\" data-initializer=\"" << EscapeXml(runs[i].name)
        << "\"><line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 30 << "\" y2=\"" << ly
        << "\" stroke=\"" << InitializerColour(i) << "\" stroke-width=\"4\"/><text x=\"" << lx + 38
        << "\" y=\"" << ly + 4 << "\">" << EscapeXml(runs[i].name) << " (" << EscapeXml(verdict)
        << ")</text></g>\n";
  }
  ly += 8;
  auto key = [&](const std::string& cls, const std::string& mark, const std::string& label) {
    svg << "<g class=\"legend-key " << cls << "\">" << mark << "<text x=\"" << lx + 38 << "\" y=\""
        << ly + 4 << "\">" << label << "</text></g>\n";
    ly += 22;
  };
  key("guess",
      "<line x1=\"" + std::to_string(lx) + "\" y1=\"" + std::to_string(ly) + "\" x2=\"" +
          std::to_string(lx + 30) + "\" y2=\"" + std::to_string(ly) +
          "\" stroke=\"black\" stroke-width=\"2\" stroke-dasharray=\"6,4\"/>",
      "initial guess (dashed)");
  key("solution",
      "<line x1=\"" + std::to_string(lx) + "\" y1=\"" + std::to_string(ly) + "\" x2=\"" +
          std::to_string(lx + 30) + "\" y2=\"" + std::to_string(ly) +
          "\" stroke=\"black\" stroke-width=\"4\"/>",
      "solution (solid)");
  key("problem-start",
      "<circle cx=\"" + std::to_string(lx + 15) + "\" cy=\"" + std::to_string(ly) +
          "\" r=\"6\" fill=\"white\" stroke=\"black\" stroke-width=\"2\"/>",
      "start");
  key("problem-target",
      "<rect x=\"" + std::to_string(lx + 9) + "\" y=\"" + std::to_string(ly - 6) +
          "\" width=\"12\" height=\"12\" fill=\"black\"/>",
      "target");
  auto in_view = [&](const Eigen::Vector3d& p) {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  };
  if (in_view(s.problem.world.start) || in_view(s.problem.world.goal)) {
    key("world-start-goal",
        "<circle cx=\"" + std::to_string(lx + 8) + "\" cy=\"" + std::to_string(ly) +
            "\" r=\"5\" fill=\"green\"/><circle cx=\"" + std::to_string(lx + 22) + "\" cy=\"" +
            std::to_string(ly) + "\" r=\"5\" fill=\"red\"/>",
        "the world's start and goal");
  }
  key("obstacle",
      "<rect x=\"" + std::to_string(lx + 5) + "\" y=\"" + std::to_string(ly - 7) +
          "\" width=\"20\" height=\"14\" fill=\"#7f7f9f\" stroke=\"black\"/>",
      s.problem.map_source == "known" ? "obstacle" : "obstacle (grey cells: the depth map)");
  svg << "</g>\n</svg>\n";
  return svg.str();
}

void WriteSolveSvg(const std::string& path, const SolveSetup& s,
                   const std::vector<SolveRun>& runs) {
  std::ofstream out(path);
  if (!out) throw InputError("--svg: " + path + ": cannot write file");
  out << SolveSvg(s, runs);
  if (!out) throw InputError("--svg: " + path + ": write failed");
  std::cerr << "wrote " << path << "\n";
}

// --- Several initializers -------------------------------------------------------------------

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

// Solves, judges, records and prints. One initializer: the exit code is 0 only for an accepted
// solution. Several: 0 when every one of them ran (a rejected plan is a result in the table).
int RunSolve(const SolveOptions& opt, const InitializerRegistry& registry) {
  if (opt.all && !opt.initializer.empty()) {
    throw InputError("--all: give either --all or --initializer, not both");
  }
  const bool several = opt.all || opt.initializer.find(',') != std::string::npos;
  const SolveSetup setup = PrepareSolve(opt);
  if (!several) {
    const SolveRun run = SolveWith(opt, setup, ChooseInitializer(opt, setup.problem, registry));
    if (!opt.output.empty()) {
      WriteJsonFile(opt.output, run.record);
      std::cerr << "wrote " << opt.output << "\n";
    }
    if (!opt.svg.empty()) WriteSolveSvg(opt.svg, setup, {run});
    if (opt.json) {
      std::cout << run.record.dump(2) << "\n";
    } else {
      PrintSolveSummary(run.record, run.result, setup.acceptance, run.verdict);
    }
    return run.record["ok"].get<bool>() ? 0 : 1;
  }
  std::vector<Skipped> skipped;
  std::vector<ChosenInitializer> chosen = ChooseSeveral(opt, setup.problem, registry, &skipped);
  std::vector<SolveRun> runs;
  for (ChosenInitializer& c : chosen) runs.push_back(SolveWith(opt, setup, std::move(c)));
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

}  // namespace

void AddSolveCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto opt = std::make_shared<SolveOptions>();
  auto* cmd = app->add_subcommand("solve", "Optimize one planning problem (warmstart.problem/1)");
  cmd->add_option("--problem", opt->problem_file, "problem file")->required();
  cmd->add_option("--initializer", opt->initializer,
                  "registered initializer (default: the problem's initial_guess, else uniform); "
                  "several, separated by commas, are compared in one table");
  cmd->add_flag("--all", opt->all,
                "compare every registered initializer (plugins included), skipping those that "
                "cannot run here");
  cmd->add_option("--params", opt->params,
                  "initializer config as a JSON object (several initializers: an object keyed by "
                  "initializer name)");
  cmd->add_option("--seed", opt->seed, "seed for randomised initializers");
  cmd->add_option("--init-budget-ms", opt->init_budget_ms,
                  "initializer deadline in ms (0: none)");
  cmd->add_option("--accept-min-clearance", opt->accept_min_clearance_m,
                  "reject a solution whose clearance on the solve's map drops below this (m; the "
                  "flights' default)");
  cmd->add_option("--accept-max-speed-ratio", opt->accept_max_speed_ratio,
                  "reject a solution whose peak speed exceeds this times the optimizer's limit "
                  "(0: no such check)");
  cmd->add_option("--retry", opt->retry,
                  "the flights' retry protocol: paper, reference or off (default: the problem "
                  "file's \"retry\", else off)")
      ->check(CLI::IsMember({"paper", "reference", "off"}));
  cmd->add_flag("--json", opt->json,
                "print the warmstart.solve/1 JSON object (several initializers: one "
                "warmstart.solve-comparison/1 object)");
  cmd->add_option("-o,--output", opt->output, "also write the JSON object to this file");
  cmd->add_option("--svg", opt->svg,
                  "write a top view: the map, each initial guess (dashed) and solution (solid)");
  cmd->add_flag("--history", opt->history,
                "record each solve's cost and gradient norm per iteration in the JSON");
  cmd->callback([opt, context, exit_code] { *exit_code = RunSolve(*opt, context->registry); });
}

}  // namespace warmstart::apps
