#pragma once

// The initializer interface: the Observation an initializer sees, its Deadline, what it returns
// (InitResult, InitStatus) and the Initializer base class plugins derive from.

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/depth_image.h"
#include "common/initial_guess.h"
#include "common/map_view.h"
#include "common/state.h"
#include "common/trajectory.h"

namespace warmstart {

// A point in wall-clock time by which an initializer must return.
class Deadline {
 public:
  static Deadline Never() { return Deadline(Clock::time_point::max()); }
  static Deadline InMs(double ms) {
    return Deadline(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double, std::milli>(ms)));
  }
  // The clock's epoch: always in the past, and far enough from time_point::min() that
  // remaining_ms() cannot overflow.
  static Deadline Expired() { return Deadline(Clock::time_point{}); }
  bool expired() const { return Clock::now() >= at_; }
  // Milliseconds left (negative when expired; a large number for Never()).
  double remaining_ms() const {
    if (at_ == Clock::time_point::max()) return 1e12;
    return std::chrono::duration<double, std::milli>(at_ - Clock::now()).count();
  }

 private:
  using Clock = std::chrono::steady_clock;
  explicit Deadline(Clock::time_point at) : at_(at) {}
  Clock::time_point at_;
};

// Everything an initializer may look at for one replanning problem.
struct Observation {
  const DepthImage* depth = nullptr;  // metres, +inf = no return; may be null (known-map solves)
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();  // current drone pose
  Eigen::Vector3d body_velocity = Eigen::Vector3d::Zero();         // m/s, body frame
  State start;   // planning start (the reference at t + dT_f)
  State target;  // local target
  const MapView* map = nullptr;  // non-owning, outlives the call
  const Trajectory* previous = nullptr;  // last accepted trajectory, may be null
  double previous_time_at_start_s = 0;   // time on `previous` that corresponds to `start`
  int piece_count = 3;                   // M
  int dimension = 2;                     // D (2: plane z = start altitude)
  double max_speed_mps = 1.0;            // the optimizer's speed limit
  double min_piece_duration_s = 0.5;     // the optimizer's time bounds
  double max_piece_duration_s = 5.0;
  uint64_t seed = 0;                     // for randomised initializers
};

enum class InitStatus {
  kOk,
  kNoPath,   // a geometric planner found no path
  kTimeout,  // the deadline expired first
  kFailed,   // any other failure, see message
};
const char* ToString(InitStatus status);

struct InitResult {
  InitStatus status = InitStatus::kFailed;
  std::vector<InitialGuess> candidates;  // best first
  std::string message;
  std::map<std::string, double> metrics;  // e.g. "expanded_nodes", "inference_ms"
};

// Produces initial guesses for the optimizer. Const and thread-safe: one instance may serve
// several flights at once.
class Initializer {
 public:
  virtual ~Initializer() = default;
  virtual InitResult Initialize(const Observation& observation, const Deadline& deadline) const = 0;
  // Whether Initialize() reads Observation::depth. A flight renders the full-resolution image
  // for a replan only when it is read; the default, true, is right for any initializer that
  // does not say.
  virtual bool ReadsDepth() const { return true; }
};

}  // namespace warmstart
