#pragma once

// How a flight writes down one replanning cycle: the ReplanRecord fields that come from the
// planner's result, and the sampled plan and initial guesses a flight trace keeps
// (`fly --trace`). The flight loop (sim/flight.cc) adds the timing, verdict and splice fields.

#include "planning/planner.h"
#include "sim/flight.h"

namespace warmstart::sim {

// Sets what the planner did: init_status and init_message, candidates, fell_back, the wall and
// CPU times, attempts, iterations, total_iterations, evaluations, stop_reason, and the cost and
// status of the chosen candidate ("not_optimized" for a planner that does not optimize,
// "no_trajectory" when nothing was optimized and no trajectory came back, else the first
// candidate's status when none succeeded). Leaves the latency and the verdict fields.
void RecordPlanResult(const PlanResult& plan, ReplanRecord* record);

// The plan of `record` made from `obs` at sim time t_x (taking over at t_start) and its initial
// guesses with finite waypoints and positive durations, sampled every `step_s`.
FlightTrace::Plan TracedPlan(const Observation& obs, const PlanResult& plan,
                             const ReplanRecord& record, double t_x, double t_start,
                             double step_s);

}  // namespace warmstart::sim
