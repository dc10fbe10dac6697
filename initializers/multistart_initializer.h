#pragma once

// The `multistart` initializer (the paper's expert): several sideways-shifted straight guesses,
// each optimized, the cheapest kept.

#include <vector>

#include "common/config_archive.h"
#include "planning/initializer.h"
#include "planning/registry.h"

namespace warmstart {

// The paper's expert: straight-line waypoints, and the same shifted sideways (left positive)
// by each offset; the optimizer optimizes every candidate and keeps the cheapest.
struct MultistartConfig {
  std::vector<double> offsets_m = {0.0, 0.6, -0.6};   // lateral shift of every waypoint
  std::vector<double> duration_shares = {1.5, 1.0, 1.5};  // used when it has M entries
  double duration_scale_s = 2.5;                      // duration_i = share_i x scale

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("offsets_m", &offsets_m, NonEmpty());
    a->Visit("duration_shares", &duration_shares, NonEmpty(), Positive());
    a->Visit("duration_scale_s", &duration_scale_s, Positive());
  }
};

class MultistartInitializer : public Initializer {
 public:
  explicit MultistartInitializer(MultistartConfig config) : config_(std::move(config)) {}
  InitResult Initialize(const Observation& obs, const Deadline& deadline) const override;
  bool ReadsDepth() const override { return false; }

 private:
  MultistartConfig config_;
};

InitializerInfo MultistartInitializerInfo();

}  // namespace warmstart
