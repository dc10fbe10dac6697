#pragma once

// Expert training datasets recorded by flight: the multistart expert flown through a scene, one
// sample (observation and optimized waypoints and durations) per replan.

#include <cstdint>
#include <ostream>
#include <string>

#include "learning/dataset.h"
#include "planning/registry.h"
#include "sim/flight_config.h"

namespace warmstart::learning {

// Records a training dataset by flying the expert (default `multistart`) through one scene:
// at every replan, the observation it planned on and its optimized (Q, T). Flights follow the
// reference code: the first flies the paper's start-goal pair, (0, 0) -> (30, 0); after it they
// alternate between x = -1 and x = 26, each end at a y drawn in [-2.4, 1.6] (redrawn while it
// lies within 1 m of an obstacle). A sample whose expert solve failed or whose trajectory hits
// the true world (vehicle sphere, sampled every 0.05 s) is dropped and counted.
struct ExpertDatasetConfig {
  std::string scene = "poles";      // scene generator name
  uint64_t world_seed = 1;          // the scene's seed (the paper trains on scene 1 only)
  int world_seed_count = 1;         // flight k flies world seed world_seed + k % world_seed_count
  int flights = 100;
  uint64_t first_run_seed = 1000;   // flight k uses run seed first_run_seed + k
  std::string expert = "multistart";
  int jobs = 1;                     // flights in parallel; the dataset does not depend on it
  DepthInputConfig depth;
  sim::FlightConfig flight;
};

struct ExpertDatasetSummary {
  int flights = 0, successful_flights = 0;
  int64_t samples = 0, dropped = 0;
  double wall_s = 0;
};

ExpertDatasetSummary RecordExpertDataset(const ExpertDatasetConfig& config,
                                         const InitializerRegistry& registry,
                                         const std::string& out_dir, std::ostream& progress);

}  // namespace warmstart::learning
