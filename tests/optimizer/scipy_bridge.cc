// A C entry point to this project's cost and its `reference` solver, for
// tests/optimizer/scipy_reference_test.py: SciPy's L-BFGS-B minimises the very cost the C++
// solver minimises, through ctypes, and the two are compared.
//
// Problems are recorded from real flights: the replanning problems of a Baseline flight (the
// default solver, the paper's retry protocol, a fixed latency so that the flight is the same on
// every run), with copies of the online map each replan saw. Each problem's guess is the uniform
// initializer's.

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "apps/builtin_initializers.h"
#include "mapping/occupancy_map.h"
#include "optimizer/optimizer.h"
#include "optimizer/packed_objective.h"
#include "planning/planner.h"
#include "sim/flight.h"
#include "worlds/scene_generator.h"

namespace {

using warmstart::InitialGuess;
using warmstart::MapView;
using warmstart::Observation;
namespace optimizer = warmstart::optimizer;

struct BridgeProblem {
  std::shared_ptr<const MapView> map;
  optimizer::PlanningProblem problem;
  InitialGuess guess;
  std::unique_ptr<optimizer::PackedObjective> objective;
};

struct Bridge {
  optimizer::OptimizerConfig config;  // the flight's, with preset "reference"
  std::vector<BridgeProblem> problems;
  std::string error;
};

Bridge& TheBridge() {
  static Bridge bridge;
  return bridge;
}

warmstart::sim::FlightConfig SourceFlightConfig() {
  warmstart::sim::FlightConfig flight;
  flight.retry.enabled = true;  // "paper"
  flight.latency_model = warmstart::sim::LatencyModel::kFixed;
  flight.fixed_latency_s = 0.05;
  return flight;
}

}  // namespace

extern "C" {

// Flies a Baseline flight through generated scene `scene` with `world_seed` and keeps up to
// `max_problems` of its replanning problems. Returns the number of problems held in all, or -1
// (then warmstart_bridge_error says why).
int warmstart_bridge_record(const char* scene, uint64_t world_seed, int max_problems) {
  Bridge& bridge = TheBridge();
  try {
    const warmstart::sim::FlightConfig flight = SourceFlightConfig();
    bridge.config = flight.optimizer;
    optimizer::ApplyPreset(optimizer::OptimizerPreset::kReference, &bridge.config);
    warmstart::InitializerRegistry registry;
    warmstart::RegisterBuiltinInitializers(&registry);
    const auto uniform = registry.Make("uniform", nlohmann::json::object(), "bridge");
    const warmstart::worlds::World world = warmstart::worlds::GenerateScene(scene, world_seed);
    warmstart::sim::FlightInfo info;
    info.scene = scene;
    info.world_seed = world_seed;
    info.planner = "uniform";
    int kept = 0;
    auto keep = [&](const Observation& obs, const warmstart::PlanResult&) {
      if (kept >= max_problems) return;
      const auto* snapshot = dynamic_cast<const warmstart::mapping::EsdfSnapshot*>(obs.map);
      if (snapshot == nullptr) throw std::logic_error("the flight's map is not an EsdfSnapshot");
      BridgeProblem p;
      p.map = std::make_shared<const warmstart::mapping::EsdfSnapshot>(*snapshot);
      Observation copy = obs;
      copy.map = p.map.get();
      copy.depth = nullptr;
      copy.previous = nullptr;
      p.problem = warmstart::ProblemFromObservation(copy);
      const warmstart::InitResult init =
          uniform->Initialize(copy, warmstart::Deadline::Never());
      if (init.candidates.empty()) return;
      p.guess = init.candidates.front();
      bridge.problems.push_back(std::move(p));
      ++kept;
    };
    warmstart::sim::Fly(world, registry, info, flight, nullptr, keep);
    return static_cast<int>(bridge.problems.size());
  } catch (const std::exception& e) {
    bridge.error = e.what();
    return -1;
  }
}

const char* warmstart_bridge_error() { return TheBridge().error.c_str(); }

// The number of variables of problem i (its x: waypoints, then one tau per piece), or -1.
int warmstart_bridge_size(int i) {
  Bridge& bridge = TheBridge();
  if (i < 0 || i >= static_cast<int>(bridge.problems.size())) return -1;
  BridgeProblem& p = bridge.problems[i];
  if (!p.objective) {
    p.objective = std::make_unique<optimizer::PackedObjective>(bridge.config, p.problem, p.guess);
  }
  return static_cast<int>(p.objective->x0().size());
}

// x0 of problem i (the uniform guess, packed as the C++ solver packs it) into x.
void warmstart_bridge_x0(int i, double* x) {
  if (warmstart_bridge_size(i) < 0) return;
  const Eigen::VectorXd& x0 = TheBridge().problems[i].objective->x0();
  std::memcpy(x, x0.data(), sizeof(double) * x0.size());
}

// The cost at x and its gradient into grad: what the C++ solver sees (+inf for a non-finite
// cost, with a zero gradient).
double warmstart_bridge_cost(int i, const double* x, double* grad) {
  const int n = warmstart_bridge_size(i);
  if (n < 0) return 0;
  const Eigen::Map<const Eigen::VectorXd> at(x, n);
  Eigen::VectorXd gradient;
  const double f = (*TheBridge().problems[i].objective)(at, &gradient);
  std::memcpy(grad, gradient.data(), sizeof(double) * n);
  return f;
}

// Solves problem i with the C++ reference solver: returns the StopReason as its index in
// optimizer::StopReasonNames() order and writes iterations and evaluations; -1 for no problem.
int warmstart_bridge_solve(int i, int* iterations, int* evaluations) {
  Bridge& bridge = TheBridge();
  if (warmstart_bridge_size(i) < 0) return -1;
  const BridgeProblem& p = bridge.problems[i];
  const optimizer::MincoOptimizer solver(bridge.config);
  const optimizer::CandidateResult result = solver.Solve(p.problem, p.guess);
  *iterations = result.stats.iterations;
  *evaluations = result.stats.evaluations;
  return static_cast<int>(result.stats.stop_reason);
}

// The name of StopReason index `reason`.
const char* warmstart_bridge_stop_reason_name(int reason) {
  return optimizer::ToString(static_cast<optimizer::StopReason>(reason));
}

}  // extern "C"
