// An example out-of-tree initializer: straight-line waypoints pushed up the map's distance
// gradient until they have the wanted clearance. Registered as "clearance-bulge".
#include <memory>

#include "common/config_archive.h"
#include "planning/guess_shapes.h"
#include "planning/initializer_info.h"
#include "planning/registry.h"

namespace {

using warmstart::InitialGuess;
using warmstart::InitResult;
using warmstart::InitStatus;
using warmstart::Observation;

struct BulgeConfig {
  double clearance_m = 0.8;  // push waypoints until they are this far from obstacles
  double step_m = 0.05;      // length of one push
  int max_steps = 40;        // pushes per waypoint
  // Each param once: read from the sweep's "params" (unknown keys are errors), written for
  // `warmstart list` and the records (common/config_archive.h).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("clearance_m", &clearance_m, warmstart::Positive());
    a->Visit("step_m", &step_m, warmstart::Positive());
    a->Visit("max_steps", &max_steps);
  }
};

class BulgeInitializer : public warmstart::Initializer {
 public:
  explicit BulgeInitializer(BulgeConfig config) : config_(config) {}
  // Reads the map, never the depth image: flights then skip rendering it.
  bool ReadsDepth() const override { return false; }

  InitResult Initialize(const Observation& obs, const warmstart::Deadline&) const override {
    InitialGuess guess;
    guess.waypoints = warmstart::StraightWaypoints(obs);
    int pushes = 0;
    for (int i = 0; i < guess.waypoints.cols(); ++i) {
      for (int step = 0; step < config_.max_steps; ++step) {
        Eigen::Vector3d p = obs.start.position;
        p.head(obs.dimension) = guess.waypoints.col(i);
        Eigen::Vector3d gradient;
        if (obs.map->Distance(p, &gradient) >= config_.clearance_m || gradient.norm() < 1e-9) break;
        guess.waypoints.col(i) += config_.step_m * gradient.head(obs.dimension).normalized();
        ++pushes;
      }
    }
    const double length = (obs.target.position - obs.start.position).head(obs.dimension).norm();
    guess.durations_s = warmstart::ClampDurations(
        obs, warmstart::BaselineDurations(obs.piece_count, length / obs.max_speed_mps));
    InitResult result;
    result.status = InitStatus::kOk;
    result.candidates.push_back(guess);
    result.metrics["pushes"] = pushes;
    return result;
  }

 private:
  BulgeConfig config_;
};

}  // namespace

extern "C" void warmstart_register_initializers(warmstart::InitializerRegistry* registry) {
  registry->Add(warmstart::MakeInitializerInfo<BulgeConfig, BulgeInitializer>(
      "clearance-bulge", "Example plugin: straight waypoints pushed out to a clearance"));
}
