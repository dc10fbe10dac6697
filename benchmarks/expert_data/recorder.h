#pragma once

// The interface the expert-flight recorder (sim/ flies `multistart`, one flight per seed) calls.
// It is sim-free so the sim can depend on it without a cycle:
//
//   DatasetWriter writer(dir, meta);
//   DatasetRecorder recorder(&writer);
//   for (seed : seeds) {
//     recorder.BeginFlight(seed);
//     // in the sim's replan hook, for every expert replan:
//     recorder.OnReplan(obs, outcome);     // or: auto hook = recorder.ReplanHook();
//     recorder.EndFlight(flight_crashed);  // drops the flight's buffered samples when it crashed
//   }
//   writer.Finish();

#include <cstdint>
#include <functional>
#include <vector>

#include "learning/dataset.h"

namespace warmstart::learning {

// What the expert did on one replan.
struct ExpertOutcome {
  bool solved = false;    // the expert's solve succeeded (optimizer status ok)
  bool collided = false;  // its trajectory collides with the true geometry
  InitialGuess solution;  // the optimized (Q, T), world frame; used when solved
};

// Called by the sim once per expert replan with the observation the expert planned on.
using ReplanHook = std::function<void(const Observation& obs, const ExpertOutcome& outcome)>;

class DatasetRecorder {
 public:
  // `writer` must outlive the recorder. The depth downsampling is the writer's meta's.
  DatasetRecorder(DatasetWriter* writer, DepthInputConfig depth);

  void BeginFlight(uint64_t seed);
  // Builds a sample (or counts a kExpertFailed / kCollision drop) and buffers it in the flight.
  void OnReplan(const Observation& obs, const ExpertOutcome& outcome);
  // Hands the flight's samples to the writer; when `crashed`, drops them (kFlightCrashed).
  void EndFlight(bool crashed);
  ReplanHook Hook();

  uint32_t flights() const { return flight_index_; }
  const std::vector<uint64_t>& seeds() const { return seeds_; }

 private:
  DatasetWriter* writer_;
  DepthInputConfig depth_;
  std::vector<DatasetSample> flight_samples_;
  std::vector<uint64_t> seeds_;
  uint32_t flight_index_ = 0;
  uint32_t replan_index_ = 0;
  bool in_flight_ = false;
};

}  // namespace warmstart::learning
