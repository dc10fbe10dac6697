#pragma once

// The `previous` initializer: a warm start from the last accepted trajectory.

#include "common/config_archive.h"
#include "initializers/uniform_initializer.h"
#include "planning/initializer.h"
#include "planning/registry.h"

namespace warmstart {

// Warm start from the previous accepted trajectory: its remaining part from the new start,
// extended in a straight line to the new target, with waypoints at equal arc-length fractions
// and durations taken from the previous trajectory's own timing (the extension flown at max
// speed). Without a previous trajectory it falls back to `uniform` (metric fallback_uniform=1).
struct PreviousConfig {
  double min_remaining_s = 0.3;  // a shorter remainder counts as no previous trajectory

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("min_remaining_s", &min_remaining_s, NonNegative());
  }
};

class PreviousInitializer : public Initializer {
 public:
  explicit PreviousInitializer(PreviousConfig config) : config_(config) {}
  InitResult Initialize(const Observation& obs, const Deadline& deadline) const override;
  bool ReadsDepth() const override { return false; }

 private:
  PreviousConfig config_;
  UniformInitializer fallback_;
};

InitializerInfo PreviousInitializerInfo();

}  // namespace warmstart
