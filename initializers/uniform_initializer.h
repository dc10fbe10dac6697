#pragma once

// The `uniform` initializer (the paper's Baseline): a straight line with baseline durations.

#include "common/config_archive.h"
#include "planning/initializer.h"
#include "planning/registry.h"

namespace warmstart {

// The paper's Baseline: waypoints evenly spaced on the start-target segment; equal durations,
// the first and last 1.5x longer.
struct UniformConfig {
  double total_duration_s = 0;  // total of the durations; 0: start-target distance / max speed

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("total_duration_s", &total_duration_s, NonNegative());
  }
};

class UniformInitializer : public Initializer {
 public:
  explicit UniformInitializer(UniformConfig config = {}) : config_(config) {}
  InitResult Initialize(const Observation& obs, const Deadline& deadline) const override;
  bool ReadsDepth() const override { return false; }
  // The guess itself, for initializers that fall back to it.
  InitialGuess Guess(const Observation& obs) const;

 private:
  UniformConfig config_;
};

InitializerInfo UniformInitializerInfo();

}  // namespace warmstart
