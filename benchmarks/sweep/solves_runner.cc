#include "benchmarks/sweep/solves_runner.h"

#include <sys/resource.h>

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "benchmarks/sweep/flight_runner.h"
#include "common/error.h"
#include "common/fnv1a.h"
#include "common/summary_statistics.h"
#include "mapping/occupancy_map.h"
#include "sim/flight.h"
#include "sim/plan_verdict.h"

namespace warmstart::sweep {
namespace {

// One replanning problem of the source flight, with everything its Observation points to.
struct RecordedProblem {
  Observation obs;  // pointers below are set when it is solved
  double sim_time_s = 0;
  std::shared_ptr<const DepthImage> depth;
  std::shared_ptr<const MapView> map;
  std::shared_ptr<const Trajectory> previous;
};

std::string Fingerprint(const Observation& obs) {
  std::string bytes;
  for (const State* s : {&obs.start, &obs.target}) {
    for (int i = 0; i < 3; ++i) {
      for (double value : {s->position(i), s->velocity(i), s->acceleration(i)}) {
        bytes.append(reinterpret_cast<const char*>(&value), sizeof(double));
      }
    }
  }
  return Hex16(Fnv1a64(bytes, kSweepHashOffsetBasis));
}

// Signed horizontal distance of p from the line start -> target (positive: left of travel).
double LateralOffset(const Eigen::Vector3d& start, const Eigen::Vector3d& target,
                     const Eigen::Vector3d& p) {
  Eigen::Vector2d axis = (target - start).head<2>();
  const double length = axis.norm();
  if (length < 1e-9) return 0.0;
  axis /= length;
  const Eigen::Vector2d d = (p - start).head<2>();
  return axis.x() * d.y() - axis.y() * d.x();
}

double MeanLateralOffset(const Observation& obs, const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  double sum = 0;
  for (const auto& p : points) sum += LateralOffset(obs.start.position, obs.target.position, p);
  return sum / static_cast<double>(points.size());
}

// `flight`: the source planner's flight config (CheckPlanner's).
std::vector<RecordedProblem> RecordSourceFlight(const SweepConfig& config,
                                                const InitializerRegistry& registry,
                                                const sim::FlightConfig& flight,
                                                const RunSpec& spec, const worlds::World& world,
                                                nlohmann::json* source_summary) {
  const PlannerSpec& source = config.solves.source_planner;
  sim::FlightInfo info;
  info.scene = spec.scene.label;
  info.world_seed = spec.world_seed;
  info.run_seed = spec.run_seed;
  info.planner = source.initializer;
  info.planner_params = source.params;
  const int limit = config.solves.max_problems_per_flight;
  std::vector<RecordedProblem> problems;
  auto keep = [&](const Observation& obs, const PlanResult&) {
    if (limit > 0 && static_cast<int>(problems.size()) >= limit) return;
    RecordedProblem p;
    p.obs = obs;
    if (obs.depth != nullptr) p.depth = std::make_shared<const DepthImage>(*obs.depth);
    if (const auto* snapshot = dynamic_cast<const mapping::EsdfSnapshot*>(obs.map)) {
      p.map = std::make_shared<const mapping::EsdfSnapshot>(*snapshot);
    } else {
      throw std::logic_error("solves: the flight's map is not an EsdfSnapshot");
    }
    if (obs.previous != nullptr) p.previous = std::make_shared<const Trajectory>(*obs.previous);
    problems.push_back(std::move(p));
  };
  const sim::FlightResult result = sim::Fly(world, registry, info, flight, nullptr, keep);
  for (size_t i = 0; i < problems.size() && i < result.replan_log.size(); ++i) {
    problems[i].sim_time_s = result.replan_log[i].sim_time_s;
  }
  *source_summary = {{"planner", source.label},
                     {"initializer", source.initializer},
                     {"success", result.success},
                     {"failure_reason", sim::ToString(result.failure)},
                     {"message", result.message},
                     {"flight_time_s", result.flight_time_s},
                     {"replans", result.replans}};
  return problems;
}

// The source flights of the runs in progress. Every planner of a cell (scene, world seed, run
// seed) solves the same recorded problems, and a sweep runs a cell's planners one after another,
// so the flight is flown once per cell instead of once per run. The problems are only read once
// recorded, so runs on several threads may share them. Holds the last few cells.
class SourceFlightCache {
 public:
  struct Entry {
    std::vector<RecordedProblem> problems;
    nlohmann::json summary;
  };
  using Fly = std::function<Entry()>;

  std::shared_ptr<const Entry> Get(const std::string& key, const Fly& fly) {
    std::promise<std::shared_ptr<const Entry>> promise;
    std::shared_future<std::shared_ptr<const Entry>> flown_or_flying;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [k, future] : entries_) {
        if (k == key) flown_or_flying = future;
      }
      if (!flown_or_flying.valid()) {
        EvictFlown();
        entries_.emplace_back(key, promise.get_future().share());
      }
    }
    if (flown_or_flying.valid()) return flown_or_flying.get();
    try {
      auto entry = std::make_shared<const Entry>(fly());
      promise.set_value(entry);
      return entry;
    } catch (...) {
      // The runs waiting on it get the same error; later ones fly again.
      promise.set_exception(std::current_exception());
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->first == key) {
          entries_.erase(it);
          break;
        }
      }
      throw;
    }
  }

 private:
  // Drops the oldest flown cells beyond kCapacity; a cell still being flown stays (a sweep with
  // more jobs than that holds more).
  void EvictFlown() {
    for (auto it = entries_.begin(); entries_.size() >= kCapacity && it != entries_.end();) {
      const bool flown =
          it->second.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
      it = flown ? entries_.erase(it) : std::next(it);
    }
  }

  static constexpr size_t kCapacity = 4;
  std::mutex mutex_;
  std::deque<std::pair<std::string, std::shared_future<std::shared_ptr<const Entry>>>> entries_;
};

// What a solve gave, apart from its times: repeated solves of one problem must agree on it.
bool SameOutcome(const PlanResult& a, const PlanResult& b) {
  if (a.ok != b.ok || a.used_fallback != b.used_fallback || a.Iterations() != b.Iterations() ||
      a.TotalIterations() != b.TotalIterations() || a.Evaluations() != b.Evaluations() ||
      a.optimization.ok() != b.optimization.ok()) {
    return false;
  }
  return !a.optimization.ok() ||
         a.optimization.best().stats.final.total == b.optimization.best().stats.final.total;
}

// The spread of the timed repeats of one problem, and what the thread's resource counters
// (getrusage) moved by per timed solve, on average.
struct RepeatSpread {
  int repeats = 1;
  bool identical = true;  // every repeat gave the same outcome
  double total_min_ms = 0, total_max_ms = 0, total_cpu_min_ms = 0, total_cpu_max_ms = 0;
  double minor_faults = 0, major_faults = 0, voluntary_switches = 0, involuntary_switches = 0;
};

// Reads and writes `kib` KiB (a buffer per thread), so that the caches hold it instead of the
// planner's data. The sum is returned so the reads cannot be dropped.
uint64_t EvictCaches(int kib) {
  thread_local std::vector<uint64_t> buffer;
  const size_t words = static_cast<size_t>(kib) * 1024 / sizeof(uint64_t);
  if (buffer.size() != words) buffer.assign(words, 1);
  uint64_t sum = 0;
  for (uint64_t& word : buffer) {
    word = word * 6364136223846793005ull + 1;
    sum += word;
  }
  return sum;
}

struct ThreadCounters {
  double minor_faults, major_faults, voluntary_switches, involuntary_switches;
};
ThreadCounters ReadThreadCounters() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return {static_cast<double>(usage.ru_minflt), static_cast<double>(usage.ru_majflt),
          static_cast<double>(usage.ru_nvcsw), static_cast<double>(usage.ru_nivcsw)};
}

// `timing.warmup` untimed solves, then `timing.repeats` timed ones, each after the cache
// eviction when asked for. The first timed solve's result, with each time the median over the
// repeats.
PlanResult TimedPlan(const Planner& planner, const Observation& obs, const SolveTiming& timing,
                     RepeatSpread* spread) {
  volatile uint64_t sink = 0;
  for (int w = 0; w < timing.warmup; ++w) {
    if (timing.evict_cache_kib > 0) sink = sink + EvictCaches(timing.evict_cache_kib);
    planner.Plan(obs, Deadline::Never());
  }
  std::vector<PlanResult> timed;
  ThreadCounters moved{0, 0, 0, 0};
  for (int r = 0; r < timing.repeats; ++r) {
    if (timing.evict_cache_kib > 0) sink = sink + EvictCaches(timing.evict_cache_kib);
    const ThreadCounters before = ReadThreadCounters();
    timed.push_back(planner.Plan(obs, Deadline::Never()));
    const ThreadCounters after = ReadThreadCounters();
    moved.minor_faults += after.minor_faults - before.minor_faults;
    moved.major_faults += after.major_faults - before.major_faults;
    moved.voluntary_switches += after.voluntary_switches - before.voluntary_switches;
    moved.involuntary_switches += after.involuntary_switches - before.involuntary_switches;
  }
  spread->minor_faults = moved.minor_faults / timing.repeats;
  spread->major_faults = moved.major_faults / timing.repeats;
  spread->voluntary_switches = moved.voluntary_switches / timing.repeats;
  spread->involuntary_switches = moved.involuntary_switches / timing.repeats;
  auto values = [&](double PlanResult::*time_ms) {
    std::vector<double> v;
    for (const PlanResult& p : timed) v.push_back(p.*time_ms);
    return v;
  };
  spread->repeats = timing.repeats;
  for (const PlanResult& again : timed) {
    spread->identical = spread->identical && SameOutcome(timed.front(), again);
  }
  const std::vector<double> total = values(&PlanResult::total_wall_ms);
  const std::vector<double> total_cpu = values(&PlanResult::total_cpu_ms);
  spread->total_min_ms = *std::min_element(total.begin(), total.end());
  spread->total_max_ms = *std::max_element(total.begin(), total.end());
  spread->total_cpu_min_ms = *std::min_element(total_cpu.begin(), total_cpu.end());
  spread->total_cpu_max_ms = *std::max_element(total_cpu.begin(), total_cpu.end());
  PlanResult first = timed.front();
  for (double PlanResult::*time_ms :
       {&PlanResult::init_wall_ms, &PlanResult::init_cpu_ms, &PlanResult::opt_wall_ms,
        &PlanResult::opt_cpu_ms, &PlanResult::total_wall_ms, &PlanResult::total_cpu_ms}) {
    first.*time_ms = MedianOr(values(time_ms), 0);  // one repeat: its own time
  }
  return first;
}

// Pins the calling thread to `cpu` (timing.pin_cpu); throws naming the CPU when it cannot.
void PinThisThread(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int error = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (error != 0) {
    throw InputError("solves.timing.pin_cpu: cannot run on CPU " + std::to_string(cpu) + ": " +
                     std::strerror(error));
  }
}

// The solver's outcome: status, iterations, the kept solve's line-search figures and the final
// cost (for a planner that does not optimize, the cost of what it flies). Returns the
// iterations recorded.
int AddOutcomeFields(const PlanResult& plan, const Planner& planner, const Observation& obs,
                     nlohmann::json* record) {
  nlohmann::json& out = *record;
  const std::string stop_reason = plan.KeptStopReason();
  out["stop_reason"] = stop_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(stop_reason);
  int iterations = 0;
  if (plan.optimization.ok()) {
    iterations = plan.Iterations();
    const auto& best = plan.optimization.best();
    out["status"] = optimizer::ToString(best.stats.status);
    out["iterations"] = iterations;
    out["initial_gradient_norm"] = best.stats.initial_gradient_norm;
    out["first_line_search_evaluations"] = best.stats.first_line_search_evaluations;
    out["cost"] = {{"total", best.stats.final.total},
                   {"effort", best.stats.final.effort},
                   {"time_s", best.stats.final.time_s},
                   {"obstacle", best.stats.final.obstacle},
                   {"dynamics", best.stats.final.dynamics}};
  } else {
    out["status"] = plan.ok ? "not_optimized" : "no_trajectory";
    out["iterations"] = iterations;
    if (plan.ok && !plan.guesses.empty()) {
      // A planner that does not optimize (NN-only): the cost of what it flies.
      const optimizer::CostTerms c =
          planner.optimizer().Evaluate(ProblemFromObservation(obs), plan.guesses.front());
      out["cost"] = {{"total", c.total},
                     {"effort", c.effort},
                     {"time_s", c.time_s},
                     {"obstacle", c.obstacle},
                     {"dynamics", c.dynamics}};
    }
  }
  return iterations;
}

// How the repeated timed solves of a timing study spread.
void AddRepeatFields(const RepeatSpread& spread, nlohmann::json* out) {
  nlohmann::json& o = *out;
  o["repeats"] = spread.repeats;
  o["repeats_identical"] = spread.identical;
  o["total_min_ms"] = spread.total_min_ms;
  o["total_max_ms"] = spread.total_max_ms;
  o["total_cpu_min_ms"] = spread.total_cpu_min_ms;
  o["total_cpu_max_ms"] = spread.total_cpu_max_ms;
  o["minor_faults"] = spread.minor_faults;
  o["major_faults"] = spread.major_faults;
  o["voluntary_switches"] = spread.voluntary_switches;
  o["involuntary_switches"] = spread.involuntary_switches;
}

// Where the guess and the trajectory go (mean lateral offsets, a sampled path) and `verdict`,
// the flight's own check of the plan.
void AddPathFields(const PlanResult& plan, const Observation& obs, const sim::PlanVerdict& verdict,
                   nlohmann::json* out) {
  nlohmann::json& o = *out;
  if (!plan.guesses.empty()) {
    const Eigen::MatrixXd& w = plan.guesses.front().waypoints;
    std::vector<Eigen::Vector3d> points;
    for (int j = 0; j < w.cols(); ++j) {
      points.emplace_back(w(0, j), w(1, j), w.rows() > 2 ? w(2, j) : obs.start.position.z());
    }
    o["guess_lateral_offset_m"] = MeanLateralOffset(obs, points);
  }
  if (plan.ok && !plan.trajectory.empty()) {
    std::vector<Eigen::Vector3d> samples;
    nlohmann::json path = nlohmann::json::array();
    constexpr int kSamples = 11;
    for (int i = 0; i < kSamples; ++i) {
      const Eigen::Vector3d p =
          plan.trajectory.Evaluate(plan.trajectory.duration_s() * i / (kSamples - 1), 0);
      samples.push_back(p);
      path.push_back({p.x(), p.y(), p.z()});
    }
    o["duration_s"] = plan.trajectory.duration_s();
    o["lateral_offset_m"] = MeanLateralOffset(obs, samples);
    o["path"] = path;
    o["min_map_clearance_m"] = verdict.min_map_clearance_m;
  }
  o["accepted"] = verdict.accepted();
}

// One problem solved: its record, and the figures of it that the run's record sums up.
struct SolvedProblem {
  nlohmann::json record;
  bool accepted = false;
  int iterations = 0;
  double total_ms = 0, total_cpu_ms = 0;
};

SolvedProblem SolveOne(const Planner& planner, const sim::FlightConfig& flight,
                       const SolveTiming& timing, const RecordedProblem& problem, int index) {
  Observation obs = problem.obs;
  obs.depth = problem.depth.get();
  obs.map = problem.map.get();
  obs.previous = problem.previous.get();
  ApplyOptimizerSettings(planner.optimizer().config(), &obs);
  RepeatSpread spread;
  const PlanResult plan = TimedPlan(planner, obs, timing, &spread);
  nlohmann::json out = {{"index", index},
                        {"sim_time_s", problem.sim_time_s},
                        {"fingerprint", Fingerprint(obs)},
                        {"ok", plan.ok},
                        {"fell_back", plan.used_fallback},
                        {"init_status", ToString(plan.init.status)},
                        {"candidates", static_cast<int>(plan.guesses.size())},
                        {"attempts", static_cast<int>(plan.attempts.size())},
                        {"total_iterations", plan.TotalIterations()},
                        {"evaluations", plan.Evaluations()},
                        {"init_ms", plan.init_wall_ms},
                        {"init_cpu_ms", plan.init_cpu_ms},
                        {"opt_ms", plan.opt_wall_ms},
                        {"opt_cpu_ms", plan.opt_cpu_ms},
                        {"total_ms", plan.total_wall_ms},
                        {"total_cpu_ms", plan.total_cpu_ms}};
  if (!timing.is_default()) AddRepeatFields(spread, &out);
  SolvedProblem solved;
  solved.iterations = AddOutcomeFields(plan, planner, obs, &out);
  // What the flight would have done with it (the flight's own check).
  const sim::PlanVerdict verdict = sim::JudgePlan(plan, *obs.map, flight);
  AddPathFields(plan, obs, verdict, &out);
  solved.accepted = verdict.accepted();
  solved.total_ms = plan.total_wall_ms;
  solved.total_cpu_ms = plan.total_cpu_ms;
  solved.record = std::move(out);
  return solved;
}

}  // namespace

RunFunction MakeSolvesRunFunction(const SweepConfig& config, const InitializerRegistry& registry) {
  if (config.experiment != "solves") {
    throw InputError(config.source + ": experiment: expected \"solves\" for a solves sweep, got \"" +
                     config.experiment + "\"");
  }
  const std::shared_ptr<const SceneWorlds> loaded = CheckSceneWorlds(config);
  const std::shared_ptr<const PlannerFlightConfigs> flights = CheckPlanners(config, registry);
  const sim::FlightConfig source_flight =
      CheckPlanner(config, registry, config.solves.source_planner);
  auto cache = std::make_shared<SourceFlightCache>();
  return [&config, &registry, loaded, flights, source_flight, cache](const RunSpec& spec) {
    const SolveTiming& timing = config.solves.timing;
    if (timing.pin_cpu >= 0) PinThisThread(timing.pin_cpu);
    const std::string cell = spec.scene.label + "|" + std::to_string(spec.world_seed) + "|" +
                             std::to_string(spec.run_seed);
    const auto recorded = cache->Get(cell, [&] {
      SourceFlightCache::Entry entry;
      const worlds::World world = LoadedOrGeneratedWorld(spec, config.source, *loaded);
      entry.problems =
          RecordSourceFlight(config, registry, source_flight, spec, world, &entry.summary);
      return entry;
    });
    const std::vector<RecordedProblem>& problems = recorded->problems;
    const nlohmann::json& source = recorded->summary;
    const sim::FlightConfig& flight = flights->at(spec.planner.label);
    const Planner planner =
        sim::MakeFlightPlanner(registry, spec.planner.initializer, spec.planner.params, flight);
    nlohmann::json solved = nlohmann::json::array();
    int accepted = 0;
    double iterations = 0, total_ms = 0, total_cpu_ms = 0;
    for (size_t i = 0; i < problems.size(); ++i) {
      SolvedProblem one = SolveOne(planner, flight, timing, problems[i], static_cast<int>(i));
      accepted += one.accepted ? 1 : 0;
      iterations += one.iterations;
      total_ms += one.total_ms;
      total_cpu_ms += one.total_cpu_ms;
      solved.push_back(std::move(one.record));
    }
    const double n = std::max<double>(1.0, static_cast<double>(problems.size()));
    nlohmann::json record = {{"schema", kSolvesSchema},
                             {"success", !problems.empty() && accepted == static_cast<int>(problems.size())},
                             {"failure_reason", problems.empty() ? "no_problems" : ""},
                             {"source_flight", source},
                             {"problem_count", static_cast<int>(problems.size())},
                             {"accepted_count", accepted},
                             {"mean_iterations", iterations / n},
                             {"mean_total_ms", total_ms / n},
                             {"mean_total_cpu_ms", total_cpu_ms / n},
                             {"planner_params", spec.planner.params},
                             {"problems", solved}};
    return record;
  };
}

nlohmann::json SolvesWithoutTimings(const nlohmann::json& record) {
  nlohmann::json out = record;
  auto strip = [](nlohmann::json& object) {
    for (auto it = object.begin(); it != object.end();) {
      const std::string& key = it.key();
      const bool counter = key == "minor_faults" || key == "major_faults" ||
                           key == "voluntary_switches" || key == "involuntary_switches";
      if (counter || (key.size() >= 3 && key.compare(key.size() - 3, 3, "_ms") == 0)) {
        it = object.erase(it);
      } else {
        ++it;
      }
    }
  };
  strip(out);
  if (out.contains("problems")) {
    for (auto& p : out["problems"]) strip(p);
  }
  return out;
}

}  // namespace warmstart::sweep
