#include "benchmarks/expert_data/recorder.h"

#include <stdexcept>

namespace warmstart::learning {

DatasetRecorder::DatasetRecorder(DatasetWriter* writer, DepthInputConfig depth)
    : writer_(writer), depth_(std::move(depth)) {}

void DatasetRecorder::BeginFlight(uint64_t seed) {
  if (in_flight_) throw std::logic_error("DatasetRecorder::BeginFlight inside a flight");
  in_flight_ = true;
  replan_index_ = 0;
  flight_samples_.clear();
  seeds_.push_back(seed);
}

void DatasetRecorder::OnReplan(const Observation& obs, const ExpertOutcome& outcome) {
  if (!in_flight_) throw std::logic_error("DatasetRecorder::OnReplan outside a flight");
  const uint32_t replan = replan_index_++;
  if (!outcome.solved) {
    writer_->Drop(DropReason::kExpertFailed);
    return;
  }
  if (outcome.collided) {
    writer_->Drop(DropReason::kCollision);
    return;
  }
  flight_samples_.push_back(MakeSample(obs, outcome.solution, depth_, flight_index_, replan));
}

void DatasetRecorder::EndFlight(bool crashed) {
  if (!in_flight_) throw std::logic_error("DatasetRecorder::EndFlight outside a flight");
  in_flight_ = false;
  if (crashed) {
    writer_->Drop(DropReason::kFlightCrashed, static_cast<int64_t>(flight_samples_.size()));
  } else {
    for (const auto& s : flight_samples_) writer_->Add(s);
  }
  flight_samples_.clear();
  ++flight_index_;
}

ReplanHook DatasetRecorder::Hook() {
  return [this](const Observation& obs, const ExpertOutcome& outcome) { OnReplan(obs, outcome); };
}

}  // namespace warmstart::learning
