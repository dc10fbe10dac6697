#pragma once

// The `ompl` initializer: a geometric guess from a named OMPL 1.5 planner on the map.

#include <string>
#include <vector>

#include "common/config_archive.h"
#include "planning/initializer.h"
#include "planning/registry.h"

namespace warmstart {

// Geometric guess from any OMPL 1.5 geometric planner named in the config, on the same validity
// check as `astar` (map distance >= clearance_m), within a time budget; the path is shortcut
// by line of sight and M-1 waypoints are picked by arc length; durations as `uniform`.
//
// Determinism: sampling uses a state sampler seeded from Observation::seed, the planner stops
// at its first exact solution (or at the budget), and shortcutting is deterministic, so
// planners that draw no other random numbers (RRTConnect, RRT with goal bias aside, PRM...)
// repeat exactly for a seed as long as they finish within the budget. Planners with their own
// internal random choices (e.g. goal bias of RRT*) draw those from OMPL's process-wide RNG.
//
// Projection-based planners (KPIECE family, ProjEST, SBL, PDST, STRIDE) abort inside Debian's
// OMPL 1.5.2 with Eigen 3.4 and are refused when the config is read.
struct OmplConfig {
  std::string ompl_planner = "RRTConnect";  // key "planner": an OMPL geometric planner
  double time_budget_ms = 50;  // planner time limit (the deadline also bounds it)
  double clearance_m = 0.5;
  double margin_m = 3.0;       // the sampling box: start-target box grown by this much
  double range_m = 0;          // planner step (0: OMPL's default)

  template <class Archive>
  void Serialize(Archive* a);
};

// The planner names `ompl` accepts.
std::vector<std::string> OmplPlannerNames();
// Empty when `ompl` accepts `planner`, else what was expected instead.
std::string OmplPlannerExpected(const std::string& planner);

template <class Archive>
void OmplConfig::Serialize(Archive* a) {
  a->Visit("planner", &ompl_planner);
  if (Archive::kReading) {
    const std::string expected = OmplPlannerExpected(ompl_planner);
    a->Check(expected.empty(), "planner", expected, ompl_planner);
  }
  a->Visit("time_budget_ms", &time_budget_ms, Positive());
  a->Visit("clearance_m", &clearance_m, NonNegative());
  a->Visit("margin_m", &margin_m, NonNegative());
  a->Visit("range_m", &range_m, NonNegative());
}

class OmplInitializer : public Initializer {
 public:
  explicit OmplInitializer(OmplConfig config) : config_(std::move(config)) {}
  InitResult Initialize(const Observation& obs, const Deadline& deadline) const override;
  bool ReadsDepth() const override { return false; }

 private:
  OmplConfig config_;
};

InitializerInfo OmplInitializerInfo();

}  // namespace warmstart
