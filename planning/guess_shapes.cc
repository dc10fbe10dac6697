#include "planning/guess_shapes.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace warmstart {

Eigen::VectorXd BaselineDurations(int piece_count, double total_s) {
  Eigen::VectorXd shares = Eigen::VectorXd::Ones(piece_count);
  if (piece_count >= 2) {
    shares(0) = 1.5;
    shares(piece_count - 1) = 1.5;
  }
  return shares * (total_s / shares.sum());
}

Eigen::VectorXd ClampDurations(const Observation& obs, const Eigen::VectorXd& durations_s) {
  return durations_s.cwiseMax(obs.min_piece_duration_s).cwiseMin(obs.max_piece_duration_s);
}

InitialGuess UniformGuess(const Observation& obs, double total_duration_s) {
  const double distance = (obs.target.position - obs.start.position).head(obs.dimension).norm();
  const double total = total_duration_s > 0 ? total_duration_s : distance / obs.max_speed_mps;
  InitialGuess guess;
  guess.waypoints = StraightWaypoints(obs);
  guess.durations_s = ClampDurations(obs, BaselineDurations(obs.piece_count, total));
  return guess;
}

Eigen::MatrixXd StraightWaypoints(const Observation& obs) {
  const int dim = obs.dimension;
  const Eigen::VectorXd start = obs.start.position.head(dim);
  const Eigen::VectorXd target = obs.target.position.head(dim);
  Eigen::MatrixXd waypoints(dim, obs.piece_count - 1);
  for (int i = 1; i < obs.piece_count; ++i) {
    waypoints.col(i - 1) = start + (target - start) * (static_cast<double>(i) / obs.piece_count);
  }
  return waypoints;
}

double PolylineLength(const Eigen::MatrixXd& polyline) {
  double length = 0;
  for (int i = 1; i < polyline.cols(); ++i)
    length += (polyline.col(i) - polyline.col(i - 1)).norm();
  return length;
}

Eigen::MatrixXd WaypointsAlongPolyline(const Eigen::MatrixXd& polyline, int piece_count,
                                       const Eigen::VectorXd* vertex_times,
                                       Eigen::VectorXd* waypoint_times) {
  const double total = PolylineLength(polyline);
  Eigen::MatrixXd waypoints(polyline.rows(), piece_count - 1);
  if (waypoint_times) waypoint_times->resize(piece_count - 1);
  int segment = 1;    // current segment: polyline.col(segment - 1) -> polyline.col(segment)
  double walked = 0;  // arc length at polyline.col(segment - 1)
  for (int i = 1; i < piece_count; ++i) {
    if (polyline.cols() < 2) {
      waypoints.col(i - 1) = polyline.col(0);
      if (waypoint_times) (*waypoint_times)(i - 1) = (*vertex_times)(0);
      continue;
    }
    const double wanted = total * i / piece_count;
    double length = (polyline.col(segment) - polyline.col(segment - 1)).norm();
    while (segment + 1 < polyline.cols() && walked + length < wanted) {
      walked += length;
      ++segment;
      length = (polyline.col(segment) - polyline.col(segment - 1)).norm();
    }
    const double s = length > 0 ? std::clamp((wanted - walked) / length, 0.0, 1.0) : 0.0;
    waypoints.col(i - 1) =
        polyline.col(segment - 1) + s * (polyline.col(segment) - polyline.col(segment - 1));
    if (waypoint_times) {
      (*waypoint_times)(i - 1) = (*vertex_times)(segment - 1) +
                                 s * ((*vertex_times)(segment) - (*vertex_times)(segment - 1));
    }
  }
  return waypoints;
}

Eigen::MatrixXd ShortcutPolyline(const Eigen::MatrixXd& polyline,
                                 const std::function<bool(const Eigen::VectorXd&)>& is_free,
                                 double check_step_m) {
  auto visible = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / check_step_m)));
    for (int k = 1; k < steps; ++k) {
      if (!is_free(a + (b - a) * (static_cast<double>(k) / steps))) return false;
    }
    return true;
  };
  std::vector<int> kept = {0};
  const int last = static_cast<int>(polyline.cols()) - 1;
  for (int i = 0; i < last;) {
    int j = i + 1;
    while (j < last && visible(polyline.col(i), polyline.col(j + 1))) ++j;
    kept.push_back(j);
    i = j;
  }
  Eigen::MatrixXd out(polyline.rows(), kept.size());
  for (size_t k = 0; k < kept.size(); ++k) out.col(k) = polyline.col(kept[k]);
  return out;
}

Eigen::VectorXd LeftNormal(const Observation& obs) {
  Eigen::Vector2d direction = (obs.target.position - obs.start.position).head<2>();
  if (direction.norm() < 1e-9) direction = Eigen::Vector2d::UnitX();
  direction.normalize();
  Eigen::VectorXd normal = Eigen::VectorXd::Zero(obs.dimension);
  normal(0) = -direction.y();
  normal(1) = direction.x();
  return normal;
}

}  // namespace warmstart
