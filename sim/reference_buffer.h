#pragma once

// The reference the tracking controller follows: a sequence of trajectories, each taking over
// from a sim time on. Planned trajectories are spliced in with their own time origin (the sim
// time of their t = 0, i.e. of their start state); a segment becomes the reference from its
// activation time on, which is the splice time (t_x + dT_f) or later when the plan arrived late.

#include <memory>
#include <vector>

#include "common/state.h"
#include "common/trajectory.h"

namespace warmstart::sim {

// What a splice did: when the new trajectory took over and how far the reference jumped there
// (new trajectory minus old reference at the activation time; zero for an on-time splice of a
// trajectory that starts at the old reference's state, i.e. a C2 splice).
struct SpliceOutcome {
  double activation_s = 0;
  bool late = false;  // the trajectory arrived after its origin
  Eigen::Vector3d jump_position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d jump_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d jump_acceleration_mps2 = Eigen::Vector3d::Zero();
};

class ReferenceBuffer {
 public:
  struct Segment {
    std::shared_ptr<const Trajectory> trajectory;
    double origin_s = 0;      // sim time of the trajectory's t = 0
    double activation_s = 0;  // sim time from which this segment is the reference
    int replan_index = -1;    // -1: the initial hover
  };

  // Hover at `position_m` (zero velocity and acceleration) from sim time 0 on.
  explicit ReferenceBuffer(const Eigen::Vector3d& position_m);

  // The reference at sim time t: the segment with the latest activation <= t, evaluated at
  // t - origin. Past its trajectory's end it holds the end position at rest.
  State At(double t_s) const;
  const Segment& SegmentAt(double t_s) const;

  // Makes `trajectory` (whose t = 0 is sim time origin_s) the reference from activation_s on,
  // superseding every segment that activates at or after activation_s.
  void Splice(std::shared_ptr<const Trajectory> trajectory, double origin_s, double activation_s,
              int replan_index);
  // The online framework's splice: a trajectory whose t = 0 is sim time origin_s, usable from
  // sim time available_s on, takes over at max(origin_s, available_s).
  SpliceOutcome SpliceWhenAvailable(std::shared_ptr<const Trajectory> trajectory, double origin_s,
                                    double available_s, int replan_index);
  // Drops segments that can no longer be the reference at or after sim time t.
  void Prune(double t_s);

  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;  // sorted by activation_s, strictly increasing
};

// A trajectory that stays at `position_m` for `duration_s`.
Trajectory HoverTrajectory(const Eigen::Vector3d& position_m, double duration_s);

}  // namespace warmstart::sim
