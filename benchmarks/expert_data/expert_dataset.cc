#include "benchmarks/expert_data/expert_dataset.h"

#include <memory>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <random>
#include <thread>

#include "common/error.h"
#include "sim/flight.h"
#include "worlds/collision_world.h"
#include "worlds/scene_generator.h"
#include "worlds/world.h"

namespace warmstart::learning {
namespace {

struct FlightSamples {
  std::vector<DatasetSample> samples;
  int64_t expert_failed = 0, collided = 0;
  bool success = false;
};

// The start and goal of flight k (see the header).
std::pair<Eigen::Vector3d, Eigen::Vector3d> Course(int k, uint64_t seed,
                                                   const worlds::CollisionWorld& truth) {
  if (k == 0) return {Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(30, 0, 2)};
  std::mt19937_64 rng(seed);
  auto end_at = [&](double x) {
    Eigen::Vector3d p(x, 0, 2);
    for (int attempt = 0; attempt < 50; ++attempt) {
      p.y() = worlds::UniformReal(rng, -2.4, 1.6);
      if (truth.Clearance(p) >= 1.0) return p;
    }
    throw InputError("dataset: no clear start or goal near x = " + std::to_string(x));
  };
  const bool outbound = k % 2 == 1;
  const Eigen::Vector3d a = end_at(-1.0), b = end_at(26.0);
  return outbound ? std::make_pair(a, b) : std::make_pair(b, a);
}

bool Collides(const Trajectory& trajectory, const worlds::CollisionWorld& truth, double radius) {
  std::vector<Eigen::Vector3d> points;
  for (double t = 0; t <= trajectory.duration_s(); t += 0.05) {
    points.push_back(trajectory.Evaluate(t, 0));
  }
  return truth.SweptCheck(points, radius).has_value();
}

// The dataset's description of what recorded it.
DatasetMeta ExpertDatasetMeta(const ExpertDatasetConfig& config) {
  DatasetMeta meta;
  meta.depth = config.depth;
  meta.piece_count = config.flight.piece_count;
  meta.dimension = config.flight.dimension;
  meta.min_piece_duration_s = config.flight.optimizer.time_map.min_s;
  meta.max_piece_duration_s = config.flight.optimizer.time_map.max_s;
  meta.scene = config.scene;
  for (int k = 0; k < config.flights; ++k) meta.seeds.push_back(config.first_run_seed + k);
  meta.expert_config = {{"initializer", config.expert}, {"flight", sim::ToJson(config.flight)}};
  meta.notes = {
      {"world_seed", config.world_seed},
      {"world_seed_count", config.world_seed_count},
      {"world_seed_of_flight", "world_seed + k % world_seed_count"},
      {"courses", "flight 0: (0,0)->(30,0); then alternating x=-1 <-> x=26, y in [-2.4,1.6]"}};
  return meta;
}

// Flies expert flight k through `world` (its course set here) and keeps, in `out`, a sample of
// every replan whose solve succeeded and whose trajectory misses the true world.
sim::FlightResult FlyExpert(int k, const ExpertDatasetConfig& config,
                            const InitializerRegistry& registry, worlds::World world,
                            const worlds::CollisionWorld& truth, int world_index,
                            FlightSamples* out) {
  const uint64_t run_seed = config.first_run_seed + k;
  std::tie(world.start, world.goal) = Course(k, run_seed, truth);
  uint32_t replan = 0;
  const sim::ReplanCallback hook = [&](const Observation& obs, const PlanResult& plan) {
    const uint32_t index = replan++;
    if (!plan.ok || !plan.optimization.ok()) {
      ++out->expert_failed;
      return;
    }
    if (Collides(plan.trajectory, truth, config.flight.vehicle_radius_m)) {
      ++out->collided;
      return;
    }
    out->samples.push_back(MakeSample(obs, plan.optimization.best().solution, config.depth,
                                      static_cast<uint32_t>(k), index));
  };
  sim::FlightInfo info;
  info.scene = config.scene;
  info.world_seed = config.world_seed + static_cast<uint64_t>(world_index);
  info.run_seed = run_seed;
  info.planner = config.expert;
  const sim::FlightResult flight = sim::Fly(world, registry, info, config.flight, nullptr, hook);
  out->success = flight.success;
  return flight;
}

}  // namespace

ExpertDatasetSummary RecordExpertDataset(const ExpertDatasetConfig& config,
                                         const InitializerRegistry& registry,
                                         const std::string& out_dir, std::ostream& progress) {
  if (config.flights < 1) throw InputError("--flights: expected an integer >= 1");
  const auto start = std::chrono::steady_clock::now();
  if (config.world_seed_count < 1) throw InputError("--world-seeds: expected an integer >= 1");
  std::vector<worlds::World> base_worlds;
  std::vector<std::unique_ptr<const worlds::CollisionWorld>> truths;
  for (int i = 0; i < config.world_seed_count; ++i) {
    base_worlds.push_back(worlds::GenerateScene(config.scene, config.world_seed + i));
    truths.push_back(std::make_unique<const worlds::CollisionWorld>(base_worlds.back()));
  }
  // Validate the expert once, before any flight.
  sim::MakeFlightPlanner(registry, config.expert, nlohmann::json::object(), config.flight);

  DatasetWriter writer(out_dir, ExpertDatasetMeta(config));

  std::vector<FlightSamples> results(config.flights);
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= config.flights) return;
      const int world_index = k % config.world_seed_count;
      FlightSamples& out = results[k];
      const sim::FlightResult flight = FlyExpert(k, config, registry, base_worlds[world_index],
                                                 *truths[world_index], world_index, &out);
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress << "[" << ++done << "/" << config.flights << "] flight " << k << ": "
               << (flight.success ? "success" : sim::ToString(flight.failure)) << ", "
               << out.samples.size() << " samples\n";
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min(config.jobs, config.flights));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  ExpertDatasetSummary summary;
  summary.flights = config.flights;
  for (const auto& flight : results) {  // in flight order: independent of the job count
    for (const auto& sample : flight.samples) summary.samples += writer.Add(sample) ? 1 : 0;
    writer.Drop(DropReason::kExpertFailed, flight.expert_failed);
    writer.Drop(DropReason::kCollision, flight.collided);
    summary.successful_flights += flight.success ? 1 : 0;
  }
  writer.Finish();
  for (const auto& [reason, count] : writer.dropped()) summary.dropped += count;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace warmstart::learning
