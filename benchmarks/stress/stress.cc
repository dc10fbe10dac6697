#include "benchmarks/stress/stress.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "common/math_constants.h"
#include "common/random.h"
#include "planning/guess_shapes.h"
#include "planning/planner.h"
#include "sensors/depth_camera.h"
#include "sim/flight.h"
#include "sim/plan_verdict.h"
#include "worlds/known_map.h"
#include "worlds/scene_generator.h"

namespace warmstart::stress {
namespace {

constexpr double kAltitudeM = 2.0;  // the 2-D problems' plane

std::mt19937_64 StreamFor(uint64_t seed, uint64_t salt, uint64_t index) {
  return std::mt19937_64(SplitMix64(seed ^ SplitMix64(salt ^ SplitMix64(index))));
}

worlds::World RandomBoxWorld(std::mt19937_64& rng) {
  worlds::World w;
  w.name = "random-boxes";
  w.start = Eigen::Vector3d(0, 0, kAltitudeM);
  w.goal = Eigen::Vector3d(30, 0, kAltitudeM);
  w.bounds = AlignedBox{Eigen::Vector3d(-2, -8, 0), Eigen::Vector3d(32, 8, 6)};
  const int count = 4 + worlds::UniformIndex(rng, 17);
  for (int i = 0; i < count; ++i) {
    worlds::BoxObstacle b;
    b.size = Eigen::Vector3d(worlds::UniformReal(rng, 0.3, 3.0), worlds::UniformReal(rng, 0.3, 3.0),
                             worlds::UniformReal(rng, 1.0, 6.0));
    b.center = Eigen::Vector3d(worlds::UniformReal(rng, 2, 28), worlds::UniformReal(rng, -6, 6),
                               0.5 * b.size.z());
    b.yaw_rad = worlds::UniformReal(rng, 0, kPi);
    if (worlds::UniformIndex(rng, 10) < 3) {  // tilted
      b.roll_rad = worlds::UniformReal(rng, -0.6, 0.6);
      b.pitch_rad = worlds::UniformReal(rng, -0.6, 0.6);
    }
    w.obstacles.push_back(b);
  }
  return w;
}

Eigen::Vector3d RandomDirection(std::mt19937_64& rng, int dimension) {
  const double yaw = worlds::UniformReal(rng, -kPi, kPi);
  const double pitch = dimension == 3 ? worlds::UniformReal(rng, -0.5, 0.5) : 0.0;
  return Eigen::Vector3d(std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch),
                         std::sin(pitch));
}

Eigen::Vector3d RandomPoint(std::mt19937_64& rng, const worlds::World& world, int dimension) {
  const AlignedBox& b = world.bounds;
  return Eigen::Vector3d(worlds::UniformReal(rng, b.min.x() + 1, b.max.x() - 1),
                         worlds::UniformReal(rng, b.min.y() + 1, b.max.y() - 1),
                         dimension == 3 ? worlds::UniformReal(rng, 1.5, 3.0) : kAltitudeM);
}

// A point whose clearance lies in [lo, hi) (the last draw when none does in 2000 tries).
Eigen::Vector3d PointWithClearance(std::mt19937_64& rng, const worlds::World& world, int dimension,
                                   double lo, double hi) {
  Eigen::Vector3d p = RandomPoint(rng, world, dimension);
  for (int i = 0; i < 2000; ++i) {
    const double d = worlds::SignedDistance(world, p);
    if (d >= lo && d < hi) return p;
    p = RandomPoint(rng, world, dimension);
  }
  return p;
}

Eigen::Vector3d RandomVelocity(std::mt19937_64& rng, int dimension, double speed_mps) {
  return speed_mps * RandomDirection(rng, dimension);
}

bool Inside(const AlignedBox& b, const Eigen::Vector3d& p) {
  return (p.array() > b.min.array()).all() && (p.array() < b.max.array()).all();
}

// Whether the segment a-b passes through an obstacle (sampled every 5 cm).
bool Blocked(const worlds::World& world, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.05));
  for (int i = 0; i <= steps; ++i) {
    if (worlds::SignedDistance(world, a + (b - a) * (static_cast<double>(i) / steps)) < 0) {
      return true;
    }
  }
  return false;
}

std::string StatusOf(const PlanResult& result, bool optimize) {
  if (optimize && result.optimization.ok()) {
    return optimizer::ToString(result.optimization.best().stats.status);
  }
  if (!optimize) return result.ok ? "not_optimized" : "invalid_guess";
  return result.optimization.candidates.empty()
             ? "no_candidates"
             : optimizer::ToString(result.optimization.candidates.front().stats.status);
}

// One world's shared state: maps and the camera.
struct WorldContext {
  worlds::World world;
  std::unique_ptr<mapping::EsdfMap> map_2d, map_3d;
  std::unique_ptr<sensors::DepthCamera> camera;
};

WorldContext MakeContext(uint64_t seed, int world_index) {
  WorldContext c;
  c.world = StressWorld(seed, world_index);
  worlds::KnownMapConfig flat;
  flat.altitude_m = kAltitudeM;
  c.map_2d = worlds::MakeKnownMap(c.world, flat);
  worlds::KnownMapConfig solid;
  solid.dimension = 3;
  solid.resolution_m = 0.2;
  c.map_3d = worlds::MakeKnownMap(c.world, solid);
  c.camera = std::make_unique<sensors::DepthCamera>(c.world);
  return c;
}

struct PlannerSlot {
  std::string name;
  bool optimize = true;
  std::unique_ptr<Planner> planner;
};

void Merge(const InitializerCounts& from, InitializerCounts* to) {
  to->solves += from.solves;
  to->accepted += from.accepted;
  for (const auto& [k, v] : from.by_status) to->by_status[k] += v;
  for (const auto& [k, v] : from.by_rejection) to->by_rejection[k] += v;
  for (const auto& [k, v] : from.by_kind_rejected) to->by_kind_rejected[k] += v;
  to->fell_back += from.fell_back;
  to->crashes += from.crashes;
  to->non_finite += from.non_finite;
  to->unexplained += from.unexplained;
  to->max_total_ms = std::max(to->max_total_ms, from.max_total_ms);
}

// One planner per initializer, each worker its own (planners are not shared between threads).
std::vector<PlannerSlot> MakePlannerSlots(const InitializerRegistry& registry,
                                          const std::vector<std::string>& names,
                                          const optimizer::OptimizerConfig& config) {
  std::vector<PlannerSlot> planners;
  for (const auto& name : names) {
    PlannerSlot slot;
    slot.name = name;
    slot.optimize = registry.Info(name).optimize_candidates;
    slot.planner = std::make_unique<Planner>(name, registry.Make(name, {}, "stress"),
                                             optimizer::MincoOptimizer(config), slot.optimize);
    planners.push_back(std::move(slot));
  }
  return planners;
}

// The observation of problem `index` seen through `depth` from `pose`.
Observation ObservationOf(const StressProblem& problem, const WorldContext& context, int index,
                          const optimizer::OptimizerConfig& config, const DepthImage& depth,
                          const Eigen::Isometry3d& pose) {
  Observation obs;
  obs.depth = &depth;
  obs.T_world_body = pose;
  obs.body_velocity = pose.linear().transpose() * problem.start.velocity;
  obs.start = problem.start;
  obs.target = problem.target;
  obs.map = problem.dimension == 3 ? static_cast<const MapView*>(context.map_3d.get())
                                   : context.map_2d.get();
  obs.dimension = problem.dimension;
  obs.seed = static_cast<uint64_t>(index);
  ApplyOptimizerSettings(config, &obs);
  return obs;
}

// Plans problem `index` with one planner and counts what came of it.
void SolveAndCount(const PlannerSlot& slot, const Observation& obs, const StressProblem& problem,
                   int index, const sim::FlightConfig& acceptance, InitializerCounts* counts,
                   std::vector<std::string>* crashes) {
  InitializerCounts& c = *counts;
  ++c.solves;
  PlanResult result;
  try {
    result = slot.planner->Plan(obs, Deadline::Never());
  } catch (const std::exception& e) {
    ++c.crashes;
    if (crashes->size() < 5) {
      crashes->push_back("problem " + std::to_string(index) + " (" + ToString(problem.kind) +
                         "), " + slot.name + ": " + e.what());
    }
    return;
  }
  const sim::PlanVerdict verdict = sim::JudgePlan(result, *obs.map, acceptance);
  ++c.by_status[StatusOf(result, slot.optimize)];
  if (result.used_fallback) ++c.fell_back;
  c.max_total_ms = std::max(c.max_total_ms, result.total_wall_ms);
  const bool finite_cost =
      !result.optimization.ok() || std::isfinite(result.optimization.best().stats.final.total);
  // JudgePlan already rejects an ok result whose trajectory is not finite.
  if (!finite_cost || verdict.reject_reason == "non_finite") {
    ++c.non_finite;
  }
  if (verdict.accepted()) {
    ++c.accepted;
  } else if (verdict.reject_reason.empty()) {
    ++c.unexplained;
  } else {
    ++c.by_rejection[verdict.reject_reason];
    ++c.by_kind_rejected[ToString(problem.kind)];
  }
}

}  // namespace

const char* ToString(ProblemKind kind) {
  static const EnumNames<ProblemKind> names = {
      {ProblemKind::kRandom, "random"},
      {ProblemKind::kOnTarget, "on-target"},
      {ProblemKind::kInMargin, "in-margin"},
      {ProblemKind::kBehindWall, "behind-wall"},
      {ProblemKind::kTiny, "tiny"},
      {ProblemKind::kAtLimit, "at-limit"},
      {ProblemKind::kThreeD, "three-d"}};
  return names.Name(kind);
}

worlds::World StressWorld(uint64_t seed, int world_index) {
  std::mt19937_64 rng = StreamFor(seed, 0x776f726c64ULL, static_cast<uint64_t>(world_index));
  if (world_index % 2 == 1) return RandomBoxWorld(rng);
  const std::vector<worlds::SceneInfo> scenes = worlds::SceneNames();
  const std::string& scene = scenes[(world_index / 2) % scenes.size()].name;
  return worlds::GenerateScene(scene, 1 + rng() % 1000000);
}

StressProblem DrawProblem(uint64_t seed, int index, const worlds::World& world,
                          double max_speed_mps, double safe_distance_m) {
  std::mt19937_64 rng = StreamFor(seed, 0x70726f62ULL, static_cast<uint64_t>(index));
  StressProblem p;
  p.index = index;
  p.world_index = index / kProblemsPerWorld;
  p.kind = static_cast<ProblemKind>(index % kProblemKindCount);
  p.dimension = p.kind == ProblemKind::kThreeD ? 3 : 2;
  p.with_previous = worlds::UniformIndex(rng, 2) == 1;
  const int d = p.dimension;
  auto free_point = [&] { return PointWithClearance(rng, world, d, 0.3, 1e9); };
  auto target_from = [&](const Eigen::Vector3d& start) {
    for (int i = 0; i < 200; ++i) {
      Eigen::Vector3d t = start + worlds::UniformReal(rng, 2.0, 9.0) * RandomDirection(rng, d);
      if (d == 2) t.z() = kAltitudeM;
      if (Inside(world.bounds, t) && worlds::SignedDistance(world, t) > 0.3) return t;
    }
    return free_point();
  };
  p.start.position = free_point();
  switch (p.kind) {
    case ProblemKind::kRandom:
    case ProblemKind::kThreeD:
      p.target.position = target_from(p.start.position);
      p.start.velocity = RandomVelocity(rng, d, worlds::UniformReal(rng, 0, max_speed_mps));
      p.target.velocity = RandomVelocity(rng, d, worlds::UniformReal(rng, 0, max_speed_mps));
      break;
    case ProblemKind::kOnTarget:
      p.target.position = p.start.position;
      break;
    case ProblemKind::kInMargin:
      p.start.position = PointWithClearance(rng, world, d, 0.02, safe_distance_m);
      p.target.position = target_from(p.start.position);
      p.start.velocity = RandomVelocity(rng, d, worlds::UniformReal(rng, 0, max_speed_mps));
      break;
    case ProblemKind::kBehindWall: {
      p.target.position = target_from(p.start.position);
      for (int i = 0; i < 200 && !Blocked(world, p.start.position, p.target.position); ++i) {
        p.start.position = free_point();
        p.target.position = target_from(p.start.position);
      }
      break;
    }
    case ProblemKind::kTiny:
      p.target.position = p.start.position + 1e-6 * RandomDirection(rng, d);
      break;
    case ProblemKind::kAtLimit:
      p.target.position = target_from(p.start.position);
      p.start.velocity = RandomVelocity(rng, d, max_speed_mps);
      p.target.velocity = RandomVelocity(rng, d, max_speed_mps);
      break;
  }
  const Eigen::Vector3d ahead = p.target.position - p.start.position;
  p.yaw_rad = ahead.head<2>().norm() > 1e-3 ? std::atan2(ahead.y(), ahead.x())
                                             : worlds::UniformReal(rng, -kPi, kPi);
  return p;
}

int StressReport::crashes() const {
  int n = 0;
  for (const auto& [name, c] : by_initializer) n += c.crashes;
  return n;
}
int StressReport::non_finite() const {
  int n = 0;
  for (const auto& [name, c] : by_initializer) n += c.non_finite;
  return n;
}
int StressReport::unexplained() const {
  int n = 0;
  for (const auto& [name, c] : by_initializer) n += c.unexplained;
  return n;
}

namespace {

// Draws problem `index` in the world of `context` and has every planner solve it.
void SolveWithEach(const std::vector<PlannerSlot>& planners, const WorldContext& context,
                   uint64_t seed, int index, const optimizer::OptimizerConfig& config,
                   const sim::FlightConfig& acceptance,
                   std::map<std::string, InitializerCounts>* counts,
                   std::vector<std::string>* crashes) {
  const StressProblem problem = DrawProblem(seed, index, context.world, config.cost.max_speed_mps,
                                            config.cost.safe_distance_m);
  const Eigen::Isometry3d pose = sensors::PoseFromYaw(problem.start.position, problem.yaw_rad);
  const DepthImage depth = context.camera->Render(pose, 0.0);
  Observation obs = ObservationOf(problem, context, index, config, depth, pose);
  Trajectory previous;
  if (problem.with_previous) {
    previous = optimizer::MakeTrajectory(ProblemFromObservation(obs), UniformGuess(obs));
    obs.previous = &previous;
  }
  for (const auto& slot : planners) {
    SolveAndCount(slot, obs, problem, index, acceptance, &(*counts)[slot.name], crashes);
  }
}

}  // namespace

StressReport RunStress(const InitializerRegistry& registry, const StressOptions& options) {
  std::vector<std::string> names = options.initializers;
  if (names.empty()) {
    for (const auto& name : registry.Names()) {
      if (registry.Info(name).available) names.push_back(name);
    }
  }
  const optimizer::OptimizerConfig config;
  sim::FlightConfig acceptance;
  acceptance.optimizer = config;
  acceptance.accept_max_speed_ratio = options.accept_max_speed_ratio;

  StressReport report;
  report.problems = options.problems;
  report.seed = options.seed;
  report.worlds = (options.problems + kProblemsPerWorld - 1) / kProblemsPerWorld;
  for (const auto& name : names) report.by_initializer[name];
  std::mutex merge_mutex;
  std::atomic<int> next_world{0};
  const auto t0 = std::chrono::steady_clock::now();

  auto worker = [&] {
    const std::vector<PlannerSlot> planners = MakePlannerSlots(registry, names, config);
    std::map<std::string, InitializerCounts> counts;
    std::vector<std::string> crashes;
    for (;;) {
      const int w = next_world.fetch_add(1);
      if (w >= report.worlds) break;
      const WorldContext context = MakeContext(options.seed, w);
      const int first = w * kProblemsPerWorld;
      const int last = std::min(options.problems, first + kProblemsPerWorld);
      for (int i = first; i < last; ++i) {
        SolveWithEach(planners, context, options.seed, i, config, acceptance, &counts, &crashes);
      }
    }
    std::lock_guard<std::mutex> lock(merge_mutex);
    for (const auto& [name, c] : counts) Merge(c, &report.by_initializer[name]);
    for (const auto& m : crashes) {
      if (report.crash_messages.size() < 10) report.crash_messages.push_back(m);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, options.jobs); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::sort(report.crash_messages.begin(), report.crash_messages.end());
  return report;
}

nlohmann::json ToJson(const StressReport& report) {
  nlohmann::json by_initializer = nlohmann::json::object();
  for (const auto& [name, c] : report.by_initializer) {
    by_initializer[name] = {{"solves", c.solves},
                            {"accepted", c.accepted},
                            {"rejected", c.by_rejection},
                            {"rejected_by_kind", c.by_kind_rejected},
                            {"status", c.by_status},
                            {"fell_back", c.fell_back},
                            {"crashes", c.crashes},
                            {"non_finite", c.non_finite},
                            {"unexplained", c.unexplained},
                            {"max_total_ms", c.max_total_ms}};
  }
  return {{"schema", "warmstart.stress/1"},
          {"problems", report.problems},
          {"seed", report.seed},
          {"worlds", report.worlds},
          {"crashes", report.crashes()},
          {"non_finite", report.non_finite()},
          {"unexplained", report.unexplained()},
          {"clean", report.clean()},
          {"crash_messages", report.crash_messages},
          {"by_initializer", by_initializer},
          {"wall_ms", report.wall_s * 1000.0}};
}

std::string FormatReport(const StressReport& report) {
  std::ostringstream out;
  out << "stress: " << report.problems << " problems (seed " << report.seed << ", "
      << report.worlds << " worlds) x " << report.by_initializer.size() << " initializers in "
      << report.wall_s << " s: " << report.crashes() << " crashes, " << report.non_finite()
      << " non-finite, " << report.unexplained() << " unexplained -> "
      << (report.clean() ? "clean" : "NOT CLEAN") << "\n";
  for (const auto& [name, c] : report.by_initializer) {
    out << "  " << name << ": " << c.solves << " solves, " << c.accepted << " accepted";
    for (const auto& [reason, n] : c.by_rejection) out << ", " << n << " " << reason;
    out << "; status";
    for (const auto& [status, n] : c.by_status) out << " " << status << " " << n;
    out << "; fell back " << c.fell_back << ", max " << c.max_total_ms << " ms\n";
  }
  for (const auto& m : report.crash_messages) out << "  crash: " << m << "\n";
  return out.str();
}

}  // namespace warmstart::stress
