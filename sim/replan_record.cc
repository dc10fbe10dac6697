#include "sim/replan_record.h"

#include "sim/plan_verdict.h"

namespace warmstart::sim {

void RecordPlanResult(const PlanResult& plan, ReplanRecord* record) {
  record->init_status = ToString(plan.init.status);
  record->init_message = plan.init.message;
  record->candidates = static_cast<int>(plan.guesses.size());
  record->fell_back = plan.used_fallback;
  record->init_wall_ms = plan.init_wall_ms;
  record->init_cpu_ms = plan.init_cpu_ms;
  record->opt_wall_ms = plan.opt_wall_ms;
  record->opt_cpu_ms = plan.opt_cpu_ms;
  record->total_wall_ms = plan.total_wall_ms;
  record->total_cpu_ms = plan.total_cpu_ms;
  record->attempts = static_cast<int>(plan.attempts.size());
  record->iterations = plan.Iterations();
  record->total_iterations = plan.TotalIterations();
  record->evaluations = plan.Evaluations();
  record->stop_reason = plan.KeptStopReason();
  if (plan.optimization.ok()) {
    const auto& best = plan.optimization.best();
    record->cost = best.stats.final;
    record->status = optimizer::ToString(best.stats.status);
  } else {
    record->status =
        plan.optimization.candidates.empty() && plan.ok
            ? "not_optimized"
            : (plan.optimization.candidates.empty()
                   ? "no_trajectory"
                   : optimizer::ToString(plan.optimization.candidates.front().stats.status));
  }
}

FlightTrace::Plan TracedPlan(const Observation& obs, const PlanResult& plan,
                             const ReplanRecord& record, double t_x, double t_start,
                             double step_s) {
  FlightTrace::Plan traced;
  traced.replan_index = record.index;
  traced.sim_time_s = t_x;
  traced.origin_s = t_start;
  traced.accepted = record.accepted;
  traced.trajectory = SamplePositions(plan.trajectory, step_s);
  const optimizer::PlanningProblem problem = ProblemFromObservation(obs);
  for (const auto& guess : plan.guesses) {
    if (guess.waypoints.allFinite() && guess.durations_s.allFinite() &&
        (guess.durations_s.array() > 0).all()) {
      traced.guesses.push_back(SamplePositions(optimizer::MakeTrajectory(problem, guess), step_s));
    }
  }
  return traced;
}

}  // namespace warmstart::sim
