#include "initializers/ompl_initializer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <random>

#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "planning/guess_shapes.h"
#include "planning/initializer_info.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace warmstart {
namespace {

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, PlannerFactory>& Planners() {
  static const auto* planners = new std::map<std::string, PlannerFactory>{
      {"BITstar", [](auto si) { return std::make_shared<og::BITstar>(si); }},
      {"EST", [](auto si) { return std::make_shared<og::EST>(si); }},
      {"FMT", [](auto si) { return std::make_shared<og::FMT>(si); }},
      {"InformedRRTstar", [](auto si) { return std::make_shared<og::InformedRRTstar>(si); }},
      {"LazyPRMstar", [](auto si) { return std::make_shared<og::LazyPRMstar>(si); }},
      {"PRM", [](auto si) { return std::make_shared<og::PRM>(si); }},
      {"PRMstar", [](auto si) { return std::make_shared<og::PRMstar>(si); }},
      {"RRT", [](auto si) { return std::make_shared<og::RRT>(si); }},
      {"RRTConnect", [](auto si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRTstar", [](auto si) { return std::make_shared<og::RRTstar>(si); }},
  };
  return *planners;
}

const std::vector<std::string> kRefusedPlanners = {"KPIECE1", "BKPIECE1", "LBKPIECE1", "ProjEST",
                                                   "SBL",     "pSBL",     "PDST",      "STRIDE"};

// A real vector space without the default random linear projection: no planner we allow uses
// projections, and that projection's Eigen matrix is built by our inlined Eigen code but freed
// inside libompl, which breaks as soon as the two Eigen builds allocate differently (as under
// AddressSanitizer).
class PlainRealVectorSpace : public ob::RealVectorStateSpace {
 public:
  using ob::RealVectorStateSpace::RealVectorStateSpace;
  void registerProjections() override {}
};

// Uniform sampling in the space's bounds from a generator seeded per run.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, uint64_t seed) : ob::StateSampler(space), rng_(seed) {}
  void sampleUniform(ob::State* state) override {
    const auto& bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < bounds.low.size(); ++i) {
      values[i] = bounds.low[i] + (bounds.high[i] - bounds.low[i]) * Unit();
    }
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto& bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const auto* centre = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < bounds.low.size(); ++i) {
      values[i] = std::clamp(centre[i] + distance * (2 * Unit() - 1), bounds.low[i], bounds.high[i]);
    }
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    const auto& bounds = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const auto* centre = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (size_t i = 0; i < bounds.low.size(); ++i) {
      // Box-Muller from our own uniforms, so the sequence depends only on the seed.
      const double u1 = std::max(Unit(), 1e-300), u2 = Unit();
      const double normal = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
      values[i] = std::clamp(centre[i] + stddev * normal, bounds.low[i], bounds.high[i]);
    }
  }

 private:
  double Unit() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 rng_;
};

// The search space over the start-target box grown by margin_m, cut to the map's bounds but
// always holding start and target; sampled by a generator seeded with `seed`.
std::shared_ptr<PlainRealVectorSpace> MakeSearchSpace(const MapView& map,
                                                      const Eigen::Vector3d& start,
                                                      const Eigen::Vector3d& target, int dim,
                                                      double margin_m, uint64_t seed) {
  auto space = std::make_shared<PlainRealVectorSpace>(dim);
  ob::RealVectorBounds bounds(dim);
  const AlignedBox map_bounds = map.bounds();
  for (int a = 0; a < dim; ++a) {
    const double lo = std::min(start(a), target(a)) - margin_m;
    const double hi = std::max(start(a), target(a)) + margin_m;
    bounds.setLow(a, std::min(std::max(lo, map_bounds.min(a)), std::min(start(a), target(a))));
    bounds.setHigh(a, std::max(std::min(hi, map_bounds.max(a)), std::max(start(a), target(a))));
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  return space;
}

// The point of a state: `start` with the state's first `dim` coordinates.
Eigen::Vector3d PointOf(const ob::State* state, const Eigen::Vector3d& start, int dim) {
  Eigen::Vector3d p = start;
  const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int a = 0; a < dim; ++a) p(a) = values[a];
  return p;
}

void SetStartAndGoal(const ob::StateSpacePtr& space, const Eigen::Vector3d& start,
                     const Eigen::Vector3d& target, int dim, og::SimpleSetup* setup) {
  ob::ScopedState<> start_state(space), goal_state(space);
  for (int a = 0; a < dim; ++a) {
    start_state[a] = start(a);
    goal_state[a] = target(a);
  }
  setup->setStartAndGoalStates(start_state, goal_state, 1e-6);
}

// The configured planner, with its range set where config.range_m asks for one.
ob::PlannerPtr MakePlanner(const OmplConfig& config, const ob::SpaceInformationPtr& si) {
  ob::PlannerPtr planner = Planners().at(config.ompl_planner)(si);
  if (config.range_m > 0 && planner->params().hasParam("range")) {
    planner->params().setParam("range", std::to_string(config.range_m));
  }
  return planner;
}

// The path's states as D x N points.
Eigen::MatrixXd PathPoints(const og::PathGeometric& path, const Eigen::Vector3d& start, int dim) {
  Eigen::MatrixXd points(dim, path.getStateCount());
  for (size_t k = 0; k < path.getStateCount(); ++k) {
    points.col(k) = PointOf(path.getState(k), start, dim).head(dim);
  }
  return points;
}

// The guess along `points`: waypoints by arc length, durations from its length at full speed.
void AddGuessAlong(const Eigen::MatrixXd& points, const Observation& obs, InitResult* result) {
  const double length = PolylineLength(points);
  result->metrics["path_length_m"] = length;
  result->metrics["path_vertices"] = static_cast<double>(points.cols());
  InitialGuess guess;
  guess.waypoints = WaypointsAlongPolyline(points, obs.piece_count);
  guess.durations_s =
      ClampDurations(obs, BaselineDurations(obs.piece_count, length / obs.max_speed_mps));
  result->candidates.push_back(std::move(guess));
}

}  // namespace

std::vector<std::string> OmplPlannerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Planners()) names.push_back(name);
  return names;
}

std::string OmplPlannerExpected(const std::string& planner) {
  if (std::find(kRefusedPlanners.begin(), kRefusedPlanners.end(), planner) !=
      kRefusedPlanners.end()) {
    return "a planner that does not use projections (Debian's OMPL 1.5.2 with Eigen 3.4 aborts "
           "inside KPIECE-family/projection planners)";
  }
  if (!Planners().count(planner)) {
    std::string known;
    for (const auto& n : OmplPlannerNames()) known += (known.empty() ? "" : ", ") + n;
    return "one of " + known;
  }
  return "";
}

InitResult OmplInitializer::Initialize(const Observation& obs, const Deadline& deadline) const {
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_ERROR); });
  InitResult result;
  const int dim = obs.dimension;
  const MapView& map = *obs.map;
  Eigen::Vector3d start = obs.start.position, target = obs.target.position;
  if (dim == 2) target.z() = start.z();
  const double clearance = std::min({config_.clearance_m, map.Distance(start, nullptr) - 1e-3,
                                     map.Distance(target, nullptr) - 1e-3});
  result.metrics["clearance_used_m"] = clearance;
  const double budget_ms = std::min(config_.time_budget_ms, deadline.remaining_ms());
  if (budget_ms <= 0) {
    result.status = InitStatus::kTimeout;
    result.message = "no time left for OMPL";
    return result;
  }

  auto space = MakeSearchSpace(map, start, target, dim, config_.margin_m, obs.seed);
  og::SimpleSetup setup(space);
  setup.setStateValidityChecker([&](const ob::State* state) {
    return map.Distance(PointOf(state, start, dim), nullptr) >= clearance;
  });
  const double extent = space->getMaximumExtent();
  const double resolution = map.resolution() > 0 ? map.resolution() : 0.1;
  setup.getSpaceInformation()->setStateValidityCheckingResolution(0.5 * resolution / extent);
  SetStartAndGoal(space, start, target, dim, &setup);
  setup.setPlanner(MakePlanner(config_, setup.getSpaceInformation()));

  const ob::PlannerStatus status = setup.solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(budget_ms * 1e-3),
      ob::exactSolnPlannerTerminationCondition(setup.getProblemDefinition())));
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = deadline.expired() || status == ob::PlannerStatus::TIMEOUT
                        ? InitStatus::kTimeout
                        : InitStatus::kNoPath;
    result.message = std::string("OMPL ") + config_.ompl_planner + ": " + status.asString();
    return result;
  }
  Eigen::MatrixXd points = PathPoints(setup.getSolutionPath(), start, dim);
  points = ShortcutPolyline(
      points,
      [&](const Eigen::VectorXd& p) {
        Eigen::Vector3d q = start;
        q.head(dim) = p;
        return map.Distance(q, nullptr) >= clearance;
      },
      0.5 * resolution);
  AddGuessAlong(points, obs, &result);
  result.status = InitStatus::kOk;
  return result;
}

InitializerInfo OmplInitializerInfo() {
  return MakeInitializerInfo<OmplConfig, OmplInitializer>(
      "ompl", "Any OMPL 1.5 geometric planner by name (default RRTConnect), path shortcut");
}

}  // namespace warmstart
