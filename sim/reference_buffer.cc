#include "sim/reference_buffer.h"

#include <algorithm>
#include <cassert>

namespace warmstart::sim {

Trajectory HoverTrajectory(const Eigen::Vector3d& position_m, double duration_s) {
  PolynomialPiece piece;
  piece.duration_s = duration_s;
  piece.coefficients.col(0) = position_m;
  return Trajectory({piece});
}

ReferenceBuffer::ReferenceBuffer(const Eigen::Vector3d& position_m) {
  Segment hover;
  hover.trajectory = std::make_shared<Trajectory>(HoverTrajectory(position_m, 1.0));
  segments_.push_back(hover);
}

const ReferenceBuffer::Segment& ReferenceBuffer::SegmentAt(double t_s) const {
  for (size_t i = segments_.size(); i-- > 1;) {
    if (segments_[i].activation_s <= t_s) return segments_[i];
  }
  return segments_.front();
}

State ReferenceBuffer::At(double t_s) const {
  const Segment& segment = SegmentAt(t_s);
  const double local_s = t_s - segment.origin_s;
  const Trajectory& trajectory = *segment.trajectory;
  if (local_s >= trajectory.duration_s()) {
    State hold;
    hold.position = trajectory.Evaluate(trajectory.duration_s(), 0);
    return hold;
  }
  return trajectory.StateAt(local_s);
}

void ReferenceBuffer::Splice(std::shared_ptr<const Trajectory> trajectory, double origin_s,
                             double activation_s, int replan_index) {
  assert(trajectory && !trajectory->empty());
  while (segments_.size() > 1 && segments_.back().activation_s >= activation_s) {
    segments_.pop_back();
  }
  Segment segment;
  segment.trajectory = std::move(trajectory);
  segment.origin_s = origin_s;
  segment.activation_s = activation_s;
  segment.replan_index = replan_index;
  if (segments_.size() == 1 && segments_.front().activation_s >= activation_s) {
    segments_.front() = segment;  // replaces the hover from its start
  } else {
    segments_.push_back(segment);
  }
}

SpliceOutcome ReferenceBuffer::SpliceWhenAvailable(std::shared_ptr<const Trajectory> trajectory,
                                                   double origin_s, double available_s,
                                                   int replan_index) {
  SpliceOutcome outcome;
  outcome.late = available_s > origin_s;
  outcome.activation_s = std::max(origin_s, available_s);
  const State before = At(outcome.activation_s);
  const State after = trajectory->StateAt(outcome.activation_s - origin_s);
  outcome.jump_position_m = after.position - before.position;
  outcome.jump_velocity_mps = after.velocity - before.velocity;
  outcome.jump_acceleration_mps2 = after.acceleration - before.acceleration;
  Splice(std::move(trajectory), origin_s, outcome.activation_s, replan_index);
  return outcome;
}

void ReferenceBuffer::Prune(double t_s) {
  size_t first = 0;  // the segment active at t
  for (size_t i = 1; i < segments_.size(); ++i) {
    if (segments_[i].activation_s <= t_s) first = i;
  }
  if (first > 0) segments_.erase(segments_.begin(), segments_.begin() + first);
}

}  // namespace warmstart::sim
